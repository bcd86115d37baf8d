#!/usr/bin/env bash
# The merge job of scripts/slurm/run-array.sh: checks that every shard of this submission left
# a status file saying it succeeded, then runs `hydra-exp merge` and `hydra-exp report` into
# OUT, and leaves SHARD_ROOT/status/merge.
# usage: merge-task.sh HYDRA_EXP N SHARD_ROOT OUT ARRAY_JOB_ID
set -euo pipefail

if [ $# -ne 5 ]; then
  echo "usage: merge-task.sh HYDRA_EXP N SHARD_ROOT OUT ARRAY_JOB_ID" >&2
  exit 2
fi
bin="$1" n="$2" root="$3" out="$4" array_id="$5"
mkdir -p "$root/status"
status="$root/status/merge"
rm -f -- "$status"
started="$(date -u +%Y-%m-%dT%H:%M:%SZ)"

finish() {
  local rc="$1" why="$2"
  printf 'exit=%s\narray_job=%s\njob=%s\nstarted=%s\nended=%s\nwhy=%s\n' \
    "$rc" "$array_id" "${SLURM_JOB_ID:-}" "$started" "$(date -u +%Y-%m-%dT%H:%M:%SZ)" "$why" \
    >"$status.tmp.$$"
  mv -f -- "$status.tmp.$$" "$status"
  echo "merge: $why"
  exit "$rc"
}

# key=value lookup in a status file, without sourcing it.
field() { sed -n "s/^$2=//p" "$1" | head -n 1; }

problems=()
dirs=()
for k in $(seq 1 "$n"); do
  f="$root/status/shard-$k"
  dirs+=("$root/shard-$k")
  if [ ! -f "$f" ]; then
    problems+=("shard $k/$n left no status file $f (the task never ran or was killed; see $root/logs/shard-${array_id}_$((k - 1)).log)")
    continue
  fi
  got_array="$(field "$f" array_job)" rc="$(field "$f" exit)"
  if [ "$got_array" != "$array_id" ]; then
    problems+=("shard $k/$n: status file $f is from array job '${got_array}', not $array_id (stale)")
  elif [ "$rc" != 0 ]; then
    problems+=("shard $k/$n failed with exit ${rc:-?} (see $root/logs/shard-${array_id}_$((k - 1)).log)")
  elif [ ! -s "$root/shard-$k/run.json" ]; then
    problems+=("shard $k/$n exited 0 but $root/shard-$k/run.json is missing")
  fi
done
if [ "${#problems[@]}" -gt 0 ]; then
  printf 'error: %s\n' "${problems[@]}" >&2
  finish 1 "not merged: ${#problems[@]} of $n shards missing or failed: ${problems[0]}"
fi

echo "all $n shards of array job $array_id succeeded; merging into $out"
rc=0
"$bin" merge "${dirs[@]}" --out "$out" || rc=$?
[ "$rc" = 0 ] || finish "$rc" "hydra-exp merge failed with exit $rc"
"$bin" report "$out" || rc=$?
[ "$rc" = 0 ] || finish "$rc" "merged, but hydra-exp report failed with exit $rc"
finish 0 "merged $n shards into $out"
