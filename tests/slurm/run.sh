#!/usr/bin/env bash
# End-to-end test of scripts/slurm/run-array.sh on a real single-node Slurm cluster
# (../shared/cluster/slurm-ci.sh): experiments/smoke.yaml as a 3-shard job array plus merge
# job must give battles.parquet, trials.parquet, repairs.parquet and run.json byte-identical
# to a single-machine `hydra-exp run`. Also checks a re-submission (resume), a failing shard
# (the merge must not run) and the merge job's status checks. See docs/cluster.md.
#
# Needs root (slurm-ci.sh starts munged, slurmctld and slurmd). Exits non-zero on any
# difference or failure. Environment:
#   HYDRA_EXP        binary to test (default: cargo build --release, then its binary)
#   SLURM_CI         path of slurm-ci.sh (default: ../shared/cluster/slurm-ci.sh)
#   SLURM_TEST_TIMEOUT  seconds to wait for each submission (default 600)
#   KEEP=1           keep the work directory
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$repo"
slurm_ci="${SLURM_CI:-$repo/../shared/cluster/slurm-ci.sh}"
timeout_s="${SLURM_TEST_TIMEOUT:-600}"
shards=3
experiment="$repo/experiments/smoke.yaml"
deterministic=(battles.parquet trials.parquet repairs.parquet run.json)

say() { printf '[slurm-test %s] %s\n' "$(date -u +%H:%M:%S)" "$*"; }
fail() { printf '[slurm-test] FAIL: %s\n' "$*" >&2; exit 1; }
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

[ "$(id -u)" = 0 ] || fail "needs root: slurm-ci.sh starts the Slurm and munge daemons"
[ -x "$slurm_ci" ] || fail "slurm-ci.sh not found at $slurm_ci (set SLURM_CI)"
if [ -s /run/slurm/slurmctld.pid ] && kill -0 "$(cat /run/slurm/slurmctld.pid)" 2>/dev/null; then
  fail "a Slurm controller is already running (pid $(cat /run/slurm/slurmctld.pid)); this test starts and stops its own: stop that one with '$slurm_ci down'"
fi

work="$(mktemp -d "${TMPDIR:-/tmp}/hydra-slurm-test.XXXXXX")"
cleanup() {
  local rc=$?
  "$slurm_ci" down || true
  if [ "${KEEP:-0}" = 1 ] || [ "$rc" != 0 ]; then
    echo "[slurm-test] work directory kept: $work" >&2
  else
    rm -rf -- "$work"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# One copy of the binary for the reference run and the cluster run: a concurrent rebuild of
# the shared target directory must not make them differ.
if [ -z "${HYDRA_EXP:-}" ]; then
  say "cargo build --release"
  cargo build --release -q
  HYDRA_EXP="${CARGO_TARGET_DIR:-$repo/target}/release/hydra-exp"
fi
[ -x "$HYDRA_EXP" ] || fail "HYDRA_EXP=$HYDRA_EXP is not executable"
bin="$work/hydra-exp"
cp -- "$HYDRA_EXP" "$bin"

t=$(now)
"$slurm_ci" up
say "slurm up in $(secs "$t" "$(now)") s"

# The same absolute experiment path as run-array.sh uses: run.json records paths as given.
t=$(now)
"$bin" run "$experiment" --out "$work/single" --quiet
say "single-machine run in $(secs "$t" "$(now)") s"

# Byte-for-byte comparison of the deterministic files of two result directories.
compare() {
  local a="$1" b="$2" f bad=0
  for f in "${deterministic[@]}"; do
    if [ ! -f "$a/$f" ] || [ ! -f "$b/$f" ]; then
      echo "  $f: missing ($( [ -f "$a/$f" ] || echo "$a" ) $( [ -f "$b/$f" ] || echo "$b" ))" >&2
      bad=1
    elif ! cmp -s -- "$a/$f" "$b/$f"; then
      echo "  $f differs: sizes $(stat -c %s "$a/$f") vs $(stat -c %s "$b/$f"); first differing bytes (offset, octal a, octal b):" >&2
      cmp -l -- "$a/$f" "$b/$f" 2>&1 | head -n 5 | sed 's/^/    /' >&2 || true
      bad=1
    fi
  done
  return "$bad"
}

# Waits until the submission's jobs have left the queue; sets $elapsed (from $2).
wait_for() {
  local ids="$1" t0="$2" deadline
  deadline=$(awk -v t="$t0" -v d="$timeout_s" 'BEGIN { printf "%d", t + d }')
  while squeue -h -j "$ids" 2>/dev/null | grep -q .; do
    if [ "$(date +%s)" -ge "$deadline" ]; then
      squeue >&2 || true
      fail "jobs $ids still queued after ${timeout_s} s"
    fi
    sleep 0.25
  done
  elapsed=$(secs "$t0" "$(now)")
}

submit() { # submit OUT [run-array options...]; sets $array_job, $merge_job
  local out="$1" line
  shift
  line="$(scripts/slurm/run-array.sh "$experiment" --shards "$shards" --out "$out" --hydra-exp "$bin" "$@")"
  array_job="$(sed -n 's/^array_job=//p' <<<"$line")"
  merge_job="$(sed -n 's/^merge_job=//p' <<<"$line")"
  if [ -z "$array_job" ] || [ -z "$merge_job" ]; then fail "run-array.sh printed no job ids: $line"; fi
}

show_logs() { tail -n 20 "$1"/logs/* >&2 || true; }

# 1. The sharded run on the cluster equals the single-machine run.
out="$work/cluster/smoke"
t=$(now)
submit "$out"
wait_for "$array_job,$merge_job" "$t"
first_s="$elapsed"
say "submit to merged: $first_s s ($shards shards + merge)"
scripts/slurm/status.sh "$out.shards" || { show_logs "$out.shards"; fail "the submission did not merge"; }
compare "$work/single" "$out" || fail "merged output differs from the single-machine run (above)"
say "merged ${deterministic[*]} are byte-identical to the single-machine run"
for f in timings.parquet report.md; do [ -s "$out/$f" ] || fail "the merge wrote no $f"; done

# The comparison can fail: one flipped byte must be caught.
mkdir -p "$work/flipped"
cp -- "$out"/*.parquet "$out/run.json" "$work/flipped/"
printf '\xff' | dd of="$work/flipped/battles.parquet" bs=1 seek=100 conv=notrunc status=none
if compare "$work/single" "$work/flipped" 2>/dev/null; then
  fail "the comparison did not notice a flipped byte"
fi

# 2. Re-submitting resumes: every shard skips its finished runs, and the result is unchanged.
t=$(now)
submit "$out"
wait_for "$array_job,$merge_job" "$t"
resume_s="$elapsed"
say "re-submission (resume, nothing left to run) to merged: $resume_s s"
scripts/slurm/status.sh "$out.shards" >/dev/null || { show_logs "$out.shards"; fail "the re-submission did not merge"; }
grep -q "0 runs run, [0-9]* skipped" "$out.shards/logs/shard-${array_job}_0.log" \
  || fail "the re-submitted shard 1 did not skip its finished runs (--resume)"
compare "$work/single" "$out" || fail "the resumed merge differs from the single-machine run"

# 3. A failing shard: its status says so, and the merge job never merges.
real="$bin"
fake="$work/failing-shard-2"
# shellcheck disable=SC2016 # "$@" and "$a" belong to the generated script
printf '#!/usr/bin/env bash\nfor a in "$@"; do [ "$a" = 2/%s ] && { echo "injected failure of shard 2" >&2; exit 1; }; done\nexec %q "$@"\n' \
  "$shards" "$real" >"$fake"
chmod +x "$fake"
bad="$work/cluster/failing"
t=$(now)
line="$(scripts/slurm/run-array.sh "$experiment" --shards "$shards" --out "$bad" --hydra-exp "$fake")"
array_job="$(sed -n 's/^array_job=//p' <<<"$line")"
merge_job="$(sed -n 's/^merge_job=//p' <<<"$line")"
wait_for "$array_job,$merge_job" "$t"
rc=0
status_text="$(scripts/slurm/status.sh "$bad.shards")" || rc=$?
[ "$rc" = 1 ] || fail "status.sh exited $rc for a failed shard, expected 1: $status_text"
grep -q "shard 2/$shards: exit 1" <<<"$status_text" || fail "status.sh did not report shard 2's exit 1: $status_text"
[ ! -e "$bad/battles.parquet" ] || fail "a failed shard was merged"
say "a failing shard stops the merge ($(secs "$t" "$(now)") s)"

# 4. The merge job's own checks (run directly): a missing, failed or stale shard status.
check_merge_refuses() { # check_merge_refuses WHAT EXPECTED-MESSAGE
  local what="$1" expected="$2" msg rc=0
  msg="$(scripts/slurm/merge-task.sh "$real" "$shards" "$probe" "$work/probe-out" "$probe_array" 2>&1)" || rc=$?
  [ "$rc" != 0 ] || fail "merge-task.sh merged with $what"
  grep -q -- "$expected" <<<"$msg" || fail "merge-task.sh with $what did not say '$expected': $msg"
  [ ! -e "$work/probe-out/battles.parquet" ] || fail "merge-task.sh wrote results with $what"
}
probe="$work/probe"
cp -r -- "$out.shards" "$probe"
probe_array="$(sed -n 's/^array_job=//p' "$probe/status/shard-1")"
mv "$probe/status/shard-2" "$work/shard-2.status"
check_merge_refuses "a missing status file" "shard 2/$shards left no status file"
sed 's/^exit=0$/exit=1/' "$work/shard-2.status" >"$probe/status/shard-2"
check_merge_refuses "a failed shard" "shard 2/$shards failed with exit 1"
sed "s/^array_job=.*/array_job=999999/" "$work/shard-2.status" >"$probe/status/shard-2"
check_merge_refuses "a stale status file" "from array job '999999'"
cp "$work/shard-2.status" "$probe/status/shard-2"
scripts/slurm/merge-task.sh "$real" "$shards" "$probe" "$work/probe-out" "$probe_array" >/dev/null \
  || fail "merge-task.sh refused complete, successful shards"
compare "$work/single" "$work/probe-out" || fail "merge-task.sh output differs from the single-machine run"
say "merge job refuses missing, failed and stale shards"

say "PASS: submit-to-merged ${first_s} s, resume ${resume_s} s"
