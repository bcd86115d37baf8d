#!/usr/bin/env python3
"""Side-by-side run of our PDDL+ planner and the two anchors, ENHSP 20 and Kairos (issue #20).

Installs the anchors from PyPI into a cache outside the clone (`$HYDRA_ANCHORS`, default
`~/.cache/hydra-anchors`: `pip install --target ... up-enhsp kairos-planner`; ENHSP needs
`java` on the PATH), then runs, on the same problems with the same wall-clock and memory
limits, one after the other:

- ours: `hydra-exp plan` once, with its default: the in-process portfolio (GBFS/h_add,
  weighted A*/h_add, GBFS/h_max, each within an expansion budget; docs/planner.md,
  "Portfolio"), the same on every problem, `--timeout` the limit;
- ENHSP `-planner sat-aibr` and ENHSP `-h blind`, at the problem's Δt (`-d`);
- Kairos `solve --no-anytime --threads 1` (adaptive time steps: it has no Δt).

Every plan ours finds is checked by our validator (`hydra-exp plan --validate`, at the
problem's Δt) and by `kairos validate` (continuous time). Prints one Markdown table per
folder, the solved counts, the median ratio of our whole-process time to the best anchor's
on the problems both solve, the problems only one planner solves, and every validator
disagreement with Kairos's message. Problems: each problem/Δt row of
`pddlplus/NYX_TIMES.md`, and every `prob*.pddl` of `pddlplus-dino/` at Δt = 1.

Usage: scripts/anchors.py [--limit S] [--memory MB] [--folder pddlplus|pddlplus-dino]...
       [--bin PATH] [--only SUBSTRING] [--out FILE]
"""

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared" / "benchmarks"
CACHE = Path(os.environ.get("HYDRA_ANCHORS", Path.home() / ".cache" / "hydra-anchors"))
PLAN_LINE = re.compile(r"^\s*\d+(\.\d+)?\s*:\s*\(")


def install():
    """The ENHSP jar and the kairos command, installing them if needed."""
    jar = CACHE / "up_enhsp" / "ENHSP" / "enhsp.jar"
    kairos = CACHE / "bin" / "kairos"
    if not (jar.is_file() and kairos.is_file()):
        subprocess.run(
            [sys.executable, "-m", "pip", "install", "--quiet", "--target", str(CACHE),
             "up-enhsp", "kairos-planner"],
            check=True,
        )
    if shutil.which("java") is None:
        sys.exit("java not found: ENHSP needs a Java runtime")
    return jar, kairos


def kairos_env():
    env = dict(os.environ)
    env["PYTHONPATH"] = str(CACHE) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def problems(folder):
    """(label, domain, problem, Δt) for one benchmark folder."""
    base = SHARED / folder
    out = []
    if folder == "pddlplus":
        seen = set()
        for line in (base / "NYX_TIMES.md").read_text().splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) < 3 or "/" not in cells[0]:
                continue
            name = cells[0]
            m = re.match(r"[0-9.]+", cells[1])
            if not m:
                continue
            delta = m.group(0)
            if (name, delta) in seen:
                continue
            seen.add((name, delta))
            d, p = name.split("/")
            out.append((name, base / d / "domain.pddl", base / d / f"{p}.pddl", delta))
    else:
        for sub in sorted(x for x in base.iterdir() if x.is_dir() and x.name != "LICENSES"):
            domain = next(f for f in sorted(sub.glob("*.pddl")) if "(domain" in f.read_text().lower())
            for p in sorted(sub.glob("prob*.pddl")):
                out.append((f"{sub.name}/{p.stem}", domain, p, "1"))
    return out


def run(cmd, limit, env=None):
    """(wall seconds, exit code or None on timeout, stdout+stderr text)."""
    start = time.monotonic()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=limit, env=env)
        return time.monotonic() - start, r.returncode, r.stdout + r.stderr, r.stdout
    except subprocess.TimeoutExpired as e:
        text = (e.stdout or b"").decode(errors="replace") if isinstance(e.stdout, bytes) else (e.stdout or "")
        return time.monotonic() - start, None, text, text


def plan_lines(text):
    return [l for l in text.splitlines() if PLAN_LINE.match(l) and "waiting" not in l]


def ours(bin_, d, p, delta, limit, memory):
    """One run of `hydra-exp plan` with its default (the in-process portfolio)."""
    wall, rc, text, stdout = run(
        [bin_, "plan", str(d), str(p), "--delta", delta, "--timeout", f"{limit:.3f}",
         "--memory-mb", str(memory)],
        limit + 5,
    )
    m = re.search(r"; search time ([0-9.]+) s", text)
    search = float(m.group(1)) if m else None
    how = re.search(r"; search (\S+)", text)
    if rc == 0:
        return dict(solved=True, wall=wall, search=search, plan=stdout,
                    length=len(plan_lines(stdout)), how=how.group(1) if how else "")
    return dict(solved=False, wall=wall, search=search, plan="", length=None, how=text[-80:])


def enhsp(jar, d, p, delta, limit, memory, flags):
    wall, rc, text, _ = run(
        ["java", f"-Xmx{memory}m", "-jar", str(jar), "-o", str(d), "-f", str(p), "-d", delta] + flags,
        limit,
    )
    solved = rc is not None and "Problem Solved" in text
    m = re.search(r"Search Time \(msec\):\s*([0-9.]+)", text)
    return dict(solved=solved, wall=wall, search=float(m.group(1)) / 1000 if m else None,
                length=len(plan_lines(text)) if solved else None)


def kairos_solve(kairos, d, p, limit, memory):
    wall, rc, text, stdout = run(
        [str(kairos), "solve", str(d), str(p), "--timeout", str(int(limit)), "--no-anytime",
         "--threads", "1", "--memory", str(memory)],
        limit + 5, env=kairos_env(),
    )
    solved = rc == 0 and bool(plan_lines(stdout))
    return dict(solved=solved, wall=wall, search=None, length=len(plan_lines(stdout)) if solved else None)


def check_ours(bin_, kairos, d, p, delta, plan_text):
    """(our validator's verdict, Kairos's verdict, Kairos's message)."""
    with tempfile.NamedTemporaryFile("w", suffix=".plan", delete=False) as f:
        f.write(plan_text)
        path = f.name
    try:
        r = subprocess.run([bin_, "plan", "--validate", path, str(d), str(p), "--delta", delta],
                           capture_output=True, text=True, timeout=120)
        k = subprocess.run([str(kairos), "validate", str(d), str(p), path], capture_output=True,
                           text=True, timeout=120, env=kairos_env())
        msg = " ".join((k.stdout + k.stderr).split())[:300]
        return r.returncode == 0, k.returncode == 0, msg
    finally:
        os.unlink(path)


def cell(r):
    if not r["solved"]:
        return "no", f"{r['wall']:.2f}", "–"
    s = f"{r['wall']:.2f}" + (f" ({r['search']:.3f})" if r.get("search") is not None else "")
    return "yes", s, str(r["length"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--limit", type=float, default=60.0, help="seconds per planner run")
    ap.add_argument("--memory", type=int, default=2048, help="MiB per planner run")
    ap.add_argument("--folder", action="append", choices=["pddlplus", "pddlplus-dino"])
    ap.add_argument("--bin", default=os.environ.get("HYDRA_BIN", str(ROOT / "target/release/hydra-exp")))
    ap.add_argument("--only", default="", help="run only problems whose label contains this")
    ap.add_argument("--out", help="also write the report to this file")
    a = ap.parse_args()
    jar, kairos = install()
    lines = []

    def emit(s=""):
        print(s, flush=True)
        lines.append(s)

    emit(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} "
         f"({os.cpu_count()} cores); limit {a.limit:g} s, {a.memory} MiB per run")
    planners = ["ours", "enhsp-aibr", "enhsp-blind", "kairos"]
    for folder in a.folder or ["pddlplus", "pddlplus-dino"]:
        rows = [x for x in problems(folder) if a.only in x[0]]
        emit(f"\n### {folder} ({len(rows)} problem/Δt rows)\n")
        emit("| problem | Δt | ours | s (search) | len | ENHSP aibr | s (search) | len | ENHSP blind "
             "| s (search) | len | Kairos | s | len | our validator | kairos validate |")
        emit("|---|---|---|---:|---:|---|---:|---:|---|---:|---:|---|---:|---:|---|---|")
        results, disagreements = [], []
        for label, d, p, delta in rows:
            r = {
                "ours": ours(a.bin, d, p, delta, a.limit, a.memory),
                "enhsp-aibr": enhsp(jar, d, p, delta, a.limit, a.memory, ["-planner", "sat-aibr"]),
                "enhsp-blind": enhsp(jar, d, p, delta, a.limit, a.memory, ["-h", "blind"]),
                "kairos": kairos_solve(kairos, d, p, a.limit, a.memory),
            }
            ov, kv = "–", "–"
            if r["ours"]["solved"]:
                mine, theirs, msg = check_ours(a.bin, kairos, d, p, delta, r["ours"]["plan"])
                ov, kv = ("valid" if mine else "INVALID"), ("valid" if theirs else "invalid")
                if mine != theirs:
                    disagreements.append((label, delta, ov, kv, msg))
            cells = []
            for name in planners:
                cells.extend(cell(r[name]))
            emit(f"| {label} | {delta} | " + " | ".join(cells) + f" | {ov} | {kv} |")
            results.append((label, delta, r))
        emit("")
        for name in planners:
            emit(f"- {name}: solved {sum(r[name]['solved'] for _, _, r in results)}/{len(results)}")
        ratios = []
        for _, _, r in results:
            anchors = [r[n]["wall"] for n in planners[1:] if r[n]["solved"]]
            if r["ours"]["solved"] and anchors:
                ratios.append(r["ours"]["wall"] / min(anchors))
        if ratios:
            emit(f"- median of ours / best anchor (whole-process wall time, {len(ratios)} problems "
                 f"both solve): {statistics.median(ratios):.4f} (min {min(ratios):.4f}, max {max(ratios):.4f})")
        for name in planners:
            only = [f"{l} (Δt {dt})" for l, dt, r in results
                    if r[name]["solved"] and not any(r[o]["solved"] for o in planners if o != name)]
            emit(f"- only {name} solves: {', '.join(only) if only else 'none'}")
        missed = [f"{l} (Δt {dt})" for l, dt, r in results
                  if not r["ours"]["solved"] and any(r[n]["solved"] for n in planners[1:])]
        emit(f"- an anchor solves, ours does not: {', '.join(missed) if missed else 'none'}")
        emit(f"- validator disagreements (ours vs kairos validate): {len(disagreements)}")
        for label, delta, ov, kv, msg in disagreements:
            emit(f"  - {label} (Δt {delta}): ours {ov}, Kairos {kv}: {msg}")
    la = os.getloadavg()
    emit(f"\nload after: {la[0]:.2f} {la[1]:.2f} {la[2]:.2f}")
    if a.out:
        Path(a.out).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
