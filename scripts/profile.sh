#!/usr/bin/env bash
# Profiles a campaign by stage (issue #33): runs an experiment on one thread under
# `perf record` (sampling, no hardware counters needed) and prints
#   1. the share of CPU samples per stage, from the functions' module paths
#      (simulators, observation, problem generation, grounding, planning search, expected
#      outcome, inconsistency, repair, memo, records/Parquet/report, allocator, kernel);
#   2. timings.md's "Time by stage" table of the same run (the battles' measured seconds).
#
#   scripts/profile.sh [EXPERIMENT] [--set KEY=VALUE ...]
#   e.g. scripts/profile.sh experiments/paper.yaml --set trials=2
#
# Needs perf (Debian's linux-perf) and the release binary: $HYDRA_EXP, or
# target/release/hydra-exp under $CARGO_TARGET_DIR. The samples are self time (the release
# binary has no frame pointers), so a stage is the functions it owns, not their callees:
# the planner's search inside a repair counts as search, for example.
set -euo pipefail
cd "$(dirname "$0")/.."
exp="${1:-experiments/paper.yaml}"
[ $# -gt 0 ] && shift
bin="${HYDRA_EXP:-${CARGO_TARGET_DIR:-target}/release/hydra-exp}"
[ -x "$bin" ] || { echo "no hydra-exp binary at $bin (cargo build --release)" >&2; exit 2; }
command -v perf >/dev/null || { echo "perf not found (apt-get install linux-perf)" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
start=$(date +%s.%N)
perf record -q -F 499 -o "$work/perf.data" "$bin" run "$exp" "$@" --jobs 1 --quiet \
  --out "$work/out" >/dev/null
end=$(date +%s.%N)
echo "wall $(echo "$end - $start" | bc) s, load $(cut -d' ' -f1-3 /proc/loadavg)"
perf report -i "$work/perf.data" --no-children --sort symbol --stdio 2>/dev/null \
  | awk '
    /^ *[0-9.]+%/ {
      pct = $1; sub(/%/, "", pct); sym = $0; sub(/^ *[0-9.]+% +\[[^]]*\] +/, "", sym)
      s = "other"
      if ($0 ~ /\[k\]/) s = "kernel"
      else if (sym ~ /military::sim::observation/) s = "observation"
      else if (sym ~ /military::sim|military::novelty/) s = "simulators"
      else if (sym ~ /agent::model|pddl::parse|pddl::sexpr|pddl::check|problem_text/) s = "problem generation (text, parse, check)"
      else if (sym ~ /pddl::grounder|pddl::ground::|pddl::durative/) s = "grounding and the ground interpreter"
      else if (sym ~ /planner::|agent::heuristic/) s = "planning search and heuristics"
      else if (sym ~ /agent::expect|agent::mission/) s = "expected outcome"
      else if (sym ~ /agent::inconsistency/) s = "inconsistency"
      else if (sym ~ /agent::repair|agent::stack/) s = "repair and the agent stack"
      else if (sym ~ /agent::memo|sha2|Sha256|compress/) s = "memo keys"
      else if (sym ~ /core::fmt|alloc::fmt|fmt::/) s = "formatting"
      else if (sym ~ /polars|parquet|serde|results::|report::|metrics::|zstd|arrow/) s = "records, Parquet, report"
      else if (sym ~ /malloc|free|memmove|memcpy|memset|memcmp|realloc|alloc|unlink_chunk/) s = "allocator and copies"
      else if (sym ~ /hash|hashbrown/) s = "hashing (grounder and planner maps)"
      else if (sym ~ /libm::|rand_chacha|rng::/) s = "maths (libm) and random numbers"
      share[s] += pct
    }
    END { for (s in share) printf "%.1f\t%s\n", share[s], s }' \
  | sort -rn | awk -F'\t' 'BEGIN { print "| stage | CPU samples % |"; print "|---|---:|" }
                          { printf "| %s | %s |\n", $2, $1 }'
echo
sed -n '/^## Time by stage/,$p' "$work/out/timings.md"
