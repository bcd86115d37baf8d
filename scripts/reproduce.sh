#!/usr/bin/env bash
# Regenerates reports/paper/ from experiments/paper.yaml, or checks it (--check): the
# committed report.md, plots and trials.parquet must equal a fresh run byte for byte
# (results are deterministic across machines). Measured times go to
# reports/paper/timings.md, which is written but never compared.
#
#   scripts/reproduce.sh                      # regenerate reports/paper/ (96 trials, ≈ 20 min)
#   scripts/reproduce.sh --check              # regenerate into a temporary directory and compare
#   scripts/reproduce.sh --reduced [--check]  # the same for reports/paper/reduced/ (10 trials,
#                                             # ≈ 2 min)
#   ... --results DIR                         # keep the results in DIR (rerunning resumes)
#
# Both modes then judge the paper's qualitative claims on the fresh results
# (`hydra-exp claims`); a claim must hold unless $out/claims-known.yaml lists it with the
# reason it does not, and a listed claim that starts to hold fails the check too.
#
# Needs the release binary: $HYDRA_EXP, or target/release/hydra-exp under $CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="write"
out="reports/paper"
set_args=()
results=""
while [ $# -gt 0 ]; do
  case "$1" in
    --check) mode="check" ;;
    --reduced) out="reports/paper/reduced"; set_args=(--set trials=10) ;;
    --results) [ $# -ge 2 ] || { echo "--results needs a directory" >&2; exit 2; }; results="$2"; shift ;;
    *) echo "usage: scripts/reproduce.sh [--reduced] [--check] [--results DIR]" >&2; exit 2 ;;
  esac
  shift
done

bin="${HYDRA_EXP:-${CARGO_TARGET_DIR:-target}/release/hydra-exp}"
[ -x "$bin" ] || { echo "no hydra-exp binary at $bin (cargo build --release)" >&2; exit 2; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
if [ -n "$results" ]; then
  resume=()
  [ -e "$results/run.json" ] && resume=(--resume)
  "$bin" run experiments/paper.yaml "${set_args[@]}" --out "$results" "${resume[@]}" --quiet
  ln -s "$(cd "$results" && pwd)" "$work/results"
else
  "$bin" run experiments/paper.yaml "${set_args[@]}" --out "$work/results" --quiet
fi
claims_status=0
"$bin" claims "$work/results" --known "$out/claims-known.yaml" > "$work/claims.txt" || claims_status=$?

# What is committed: the report with its regenerating command on top, the plots, and
# trials.parquet as the summary table (one row per campaign with its metrics).
staged="$work/paper"
mkdir -p "$staged/plots"
{
  if [ "$out" = reports/paper ]; then
    echo "<!-- Regenerate: scripts/reproduce.sh (hydra-exp run experiments/paper.yaml: 96 trials). Check: scripts/reproduce.sh --check. Measured times: timings.md. -->"
  else
    echo "<!-- Regenerate: scripts/reproduce.sh --reduced (hydra-exp run experiments/paper.yaml --set trials=10). CI checks it with scripts/reproduce.sh --reduced --check. -->"
  fi
  echo
  cat "$work/results/report.md"
} > "$staged/report.md"
cp "$work/results/plots/"*.svg "$staged/plots/"
cp "$work/results/trials.parquet" "$staged/trials.parquet"

if [ "$mode" = write ]; then
  mkdir -p "$out/plots"
  cp "$staged/report.md" "$staged/trials.parquet" "$out/"
  cp "$staged/plots/"*.svg "$out/plots/"
  cp "$work/results/timings.md" "$out/timings.md"
  echo "wrote $out/ (report.md, plots/, trials.parquet; timings.md is not compared)"
  tail -n 1 "$work/claims.txt"
  if [ "$claims_status" != 0 ]; then
    cat "$work/claims.txt" >&2
    echo "the paper's claims do not hold as $out/claims-known.yaml expects" >&2
    exit 1
  fi
  exit 0
fi

status=0
files=(report.md trials.parquet)
for p in "$staged"/plots/*.svg; do files+=("plots/$(basename "$p")"); done
for f in "${files[@]}"; do
  if ! cmp -s "$staged/$f" "$out/$f"; then
    echo "$out/$f differs from a fresh run of experiments/paper.yaml ${set_args[*]}" >&2
    status=1
  fi
done
for p in "$out"/plots/*.svg; do
  [ -e "$p" ] || continue
  if [ ! -e "$staged/plots/$(basename "$p")" ]; then
    echo "$p is not written by a fresh run" >&2
    status=1
  fi
done
if [ "$status" = 0 ]; then
  echo "$out/ reproduces byte for byte"
fi
if [ "$claims_status" = 0 ]; then
  echo "the paper's claims: $(tail -n 1 "$work/claims.txt")"
else
  cat "$work/claims.txt" >&2
  echo "the paper's claims do not hold as $out/claims-known.yaml expects" >&2
  status=1
fi
exit "$status"
