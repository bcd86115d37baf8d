#!/usr/bin/env bash
# Regenerates reports/paper/ from experiments/paper.yaml, or checks it (--check): the
# committed report.md, plots, trials.parquet and battles.parquet must equal a fresh run byte
# for byte (results are deterministic across machines). Measured times go to
# reports/paper/timings.md, which is written but never compared.
#
#   scripts/reproduce.sh                      # regenerate reports/paper/ (96 trials, ≈ 5 min)
#   scripts/reproduce.sh --check              # regenerate into a temporary directory and compare
#   scripts/reproduce.sh --reduced [--check]  # the same for reports/paper/reduced/ (10 trials,
#                                             # ≈ 2 min)
#   ... --results DIR                         # keep the results in DIR (rerunning resumes)
#
# Each mode also runs experiments/paper-sensitivity.yaml (the environment and goal novelties
# with SIMULATION.md §5's original strength bounds; 32 trials, 10 reduced), whose table
# report.md shows beside the main ones. Both modes then judge the paper's qualitative
# claims on the fresh results (`hydra-exp claims`): a claim must hold unless
# $out/claims-known.yaml lists it with the reason it does not, and a listed claim that
# starts to hold fails the check too. The full report also needs a reason in
# reports/paper/DIFFERENCES.md for every paper cell far from ours (by its id).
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
# run EXPERIMENT DIR: run (or resume) an experiment into DIR.
run() {
  local resume=()
  [ -e "$2/run.json" ] && resume=(--resume)
  "$bin" run "$1" "${set_args[@]}" --out "$2" "${resume[@]}" --quiet
}
if [ -n "$results" ]; then
  mkdir -p "$results"
  ln -s "$(cd "$results" && pwd)" "$work/all"
else
  mkdir -p "$work/all"
fi
run experiments/paper.yaml "$work/all/paper"
run experiments/paper-sensitivity.yaml "$work/all/sensitivity"
"$bin" report "$work/all/paper" --sensitivity "$work/all/sensitivity" > /dev/null
res="$work/all/paper"

claims_args=(--known "$out/claims-known.yaml")
[ "$out" = reports/paper ] && claims_args+=(--differences reports/paper/DIFFERENCES.md)
claims_status=0
"$bin" claims "$res" "${claims_args[@]}" > "$work/claims.txt" || claims_status=$?

# What is committed: the report with its regenerating command on top, the plots,
# trials.parquet (one row per campaign with its metrics) and battles.parquet (every battle,
# zstd), from which every cell can be recomputed.
staged="$work/staged"
mkdir -p "$staged/plots"
{
  if [ "$out" = reports/paper ]; then
    echo "<!-- Regenerate: scripts/reproduce.sh (hydra-exp run experiments/paper.yaml: 96 trials, and experiments/paper-sensitivity.yaml). Check: scripts/reproduce.sh --check. Measured times: timings.md. -->"
  else
    echo "<!-- Regenerate: scripts/reproduce.sh --reduced (hydra-exp run experiments/paper.yaml --set trials=10, and experiments/paper-sensitivity.yaml --set trials=10). CI checks it with scripts/reproduce.sh --reduced --check. -->"
  fi
  echo
  cat "$res/report.md"
} > "$staged/report.md"
cp "$res/plots/"*.svg "$staged/plots/"
cp "$res/trials.parquet" "$res/battles.parquet" "$staged/"

if [ "$mode" = write ]; then
  mkdir -p "$out/plots"
  cp "$staged/report.md" "$staged/trials.parquet" "$staged/battles.parquet" "$out/"
  cp "$staged/plots/"*.svg "$out/plots/"
  cp "$res/timings.md" "$out/timings.md"
  echo "wrote $out/ (report.md, plots/, trials.parquet, battles.parquet; timings.md is not compared)"
  tail -n 1 "$work/claims.txt"
  if [ "$claims_status" != 0 ]; then
    cat "$work/claims.txt" >&2
    echo "the paper's claims (or the differences file) do not hold as $out/ expects" >&2
    exit 1
  fi
  exit 0
fi

status=0
files=(report.md trials.parquet battles.parquet)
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
  echo "the paper's claims: $(grep ' claims hold' "$work/claims.txt")"
  grep ' without a reason' "$work/claims.txt" || true
else
  cat "$work/claims.txt" >&2
  echo "the paper's claims (or the differences file) do not hold as $out/ expects" >&2
  status=1
fi
exit "$status"
