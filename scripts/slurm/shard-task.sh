#!/usr/bin/env bash
# One array task of scripts/slurm/run-array.sh: runs shard (SLURM_ARRAY_TASK_ID + 1) of N and
# leaves SHARD_ROOT/status/shard-K, because without an accounting daemon nothing else
# remembers a task's exit code for the merge job to check.
# usage (from sbatch --array=0-(N-1)): shard-task.sh HYDRA_EXP FILE N SHARD_ROOT [--set K=V]...
set -euo pipefail

if [ $# -lt 4 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=0-(N-1) shard-task.sh HYDRA_EXP FILE N SHARD_ROOT [--set KEY=VALUE]..." >&2
  exit 2
fi
bin="$1" file="$2" n="$3" root="$4"
shift 4
k=$((SLURM_ARRAY_TASK_ID + 1))
status="$root/status/shard-$k"
mkdir -p "$root/status"
# A status file from an earlier submission must never stand in for this one.
rm -f -- "$status"

started="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
# Slurm sends SIGTERM to every process of the task at its time limit or on scancel; keep this
# shell alive long enough to record the exit code of hydra-exp (which stops on the signal).
trap 'echo "shard $k/$n: SIGTERM (time limit or scancel)" >&2' TERM
echo "shard $k/$n on $(hostname), job ${SLURM_ARRAY_JOB_ID:-?}_${SLURM_ARRAY_TASK_ID}, started $started"
rc=0
"$bin" run "$file" --shard "$k/$n" --out "$root/shard-$k" --resume --quiet \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@" || rc=$?
ended="$(date -u +%Y-%m-%dT%H:%M:%SZ)"

printf 'shard=%s\nshards=%s\nexit=%s\narray_job=%s\ntask=%s\njob=%s\nhost=%s\nstarted=%s\nended=%s\n' \
  "$k" "$n" "$rc" "${SLURM_ARRAY_JOB_ID:-}" "$SLURM_ARRAY_TASK_ID" "${SLURM_JOB_ID:-}" \
  "$(hostname)" "$started" "$ended" >"$status.tmp.$$"
mv -f -- "$status.tmp.$$" "$status"
echo "shard $k/$n: exit $rc, ended $ended"
exit "$rc"
