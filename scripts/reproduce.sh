#!/usr/bin/env bash
# Regenerates reports/paper/ from experiments/paper.yaml, or checks it (--check): the
# committed report.md, plots and trials.parquet must equal a fresh run byte for byte
# (results are deterministic across machines). Measured times go to
# reports/paper/timings.md, which is written but never compared.
#
#   scripts/reproduce.sh                      # regenerate reports/paper/ (96 trials, ≈ 20 min)
#   scripts/reproduce.sh --check              # regenerate into a temporary directory and compare
#   scripts/reproduce.sh --reduced [--check]  # the same for reports/paper/reduced/ (10 trials,
#                                             # ≈ 2 min; what CI checks)
#
# Needs the release binary: $HYDRA_EXP, or target/release/hydra-exp under $CARGO_TARGET_DIR.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="write"
out="reports/paper"
set_args=()
for arg in "$@"; do
  case "$arg" in
    --check) mode="check" ;;
    --reduced) out="reports/paper/reduced"; set_args=(--set trials=10) ;;
    *) echo "usage: scripts/reproduce.sh [--reduced] [--check]" >&2; exit 2 ;;
  esac
done

bin="${HYDRA_EXP:-${CARGO_TARGET_DIR:-target}/release/hydra-exp}"
[ -x "$bin" ] || { echo "no hydra-exp binary at $bin (cargo build --release)" >&2; exit 2; }

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin" run experiments/paper.yaml "${set_args[@]}" --out "$work/results" --quiet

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
exit "$status"
