#!/usr/bin/env bash
# Status of a submission of scripts/slurm/run-array.sh, from the files its jobs leave (there
# is no accounting daemon to ask). usage: status.sh SHARD_ROOT   (default SHARD_ROOT: OUT.shards)
# Exit codes: 0 merged, 1 a shard or the merge failed, 3 still queued or running, 2 bad usage.
set -euo pipefail

if [ $# -ne 1 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  echo "usage: $(basename "$0") SHARD_ROOT   (the OUT.shards directory run-array.sh printed)" >&2
  exit 2
fi
root="$1"
sub="$root/submission"
[ -f "$sub" ] || { echo "$(basename "$0"): $sub not found: not a run-array.sh shard root" >&2; exit 2; }
field() { sed -n "s/^$2=//p" "$1" | head -n 1; }
array_id="$(field "$sub" array_job)" merge_id="$(field "$sub" merge_job)" n="$(field "$sub" shards)"

queued=""
if command -v squeue >/dev/null; then
  queued="$(squeue -h -j "$array_id,$merge_id" -o '%i %T %r' 2>/dev/null || true)"
fi
echo "submission: array job $array_id ($n shards), merge job $merge_id -> $(field "$sub" out)"
failed=0
for k in $(seq 1 "$n"); do
  f="$root/status/shard-$k"
  if [ -f "$f" ] && [ "$(field "$f" array_job)" = "$array_id" ]; then
    rc="$(field "$f" exit)"
    [ "$rc" = 0 ] || failed=1
    printf 'shard %s/%s: exit %s  (%s .. %s on %s)\n' "$k" "$n" "$rc" \
      "$(field "$f" started)" "$(field "$f" ended)" "$(field "$f" host)"
  else
    printf 'shard %s/%s: no status yet\n' "$k" "$n"
  fi
done
f="$root/status/merge"
merged=0
if [ -f "$f" ] && [ "$(field "$f" array_job)" = "$array_id" ]; then
  printf 'merge: exit %s  %s\n' "$(field "$f" exit)" "$(field "$f" why)"
  if [ "$(field "$f" exit)" = 0 ]; then merged=1; else failed=1; fi
else
  echo "merge: not run yet"
fi
if [ -n "$queued" ]; then
  echo "in the queue:"
  printf '  %s\n' "$queued"
fi
if [ "$merged" = 1 ]; then exit 0; fi
if [ -n "$queued" ] && [ "$failed" = 0 ]; then exit 3; fi
exit 1
