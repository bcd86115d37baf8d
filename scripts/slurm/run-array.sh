#!/usr/bin/env bash
# Submits a hydra-exp experiment to Slurm: a job array with one shard per task, then a merge
# job that runs once every task has succeeded (--dependency=afterok). See docs/cluster.md.
#
# Layout (SHARDS defaults to OUT.shards, beside OUT):
#   SHARDS/shard-K/          `hydra-exp run FILE --shard K/N --resume` output of shard K
#   SHARDS/status/shard-K    written by shard K when it ends: exit code, job ids, times
#   SHARDS/status/merge      written by the merge job when it ends
#   SHARDS/logs/             Slurm stdout/stderr of every task and of the merge job
#   SHARDS/bin/hydra-exp     the binary every task runs (copied at submission, so a rebuild
#                            while the array waits cannot mix two versions in one result)
#   OUT/                     the merged result set, equal to a single-machine run
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"

usage() {
  cat <<EOF
usage: $(basename "$0") [options] FILE --shards N --out DIR

Submit experiment FILE as a Slurm job array of N shards plus a merge job.

required:
  FILE                    the experiment file (e.g. experiments/smoke.yaml)
  -n, --shards N          number of shards (array tasks), N >= 1
  -o, --out DIR           merged output directory

options:
  --shard-root DIR        where shard outputs, status files and logs go (default: DIR.shards)
  --hydra-exp PATH        the hydra-exp binary (default: \$HYDRA_EXP, else
                          \$CARGO_TARGET_DIR/release/hydra-exp, else target/release/hydra-exp)
  --set KEY=VALUE         override passed to every shard (repeatable), as for hydra-exp run
  -p, --partition NAME    sbatch --partition
  -t, --time LIMIT        sbatch --time, per task (e.g. 30:00)
  -c, --cpus-per-task N   sbatch --cpus-per-task; each shard runs with --jobs N (default 1)
  --max-parallel M        at most M array tasks at once (sbatch --array=...%M)
  --job-name NAME         job name (default: hydra-<experiment file name>)
  --sbatch-arg ARG        any other sbatch argument, for both jobs (repeatable),
                          e.g. --sbatch-arg=--account=proj
  --dry-run               print the sbatch commands and submit nothing
  -h, --help              this help

Re-submitting the same command resumes: every shard runs with --resume and skips the
runs it already finished. Exit codes: 0 submitted, 1 sbatch failed, 2 bad arguments.
EOF
}

die_usage() {
  printf '%s: %s\n' "$(basename "$0")" "$1" >&2
  printf "run '%s --help' for usage\n" "$(basename "$0")" >&2
  exit 2
}

# Value of an option: `--opt VALUE` or `--opt=VALUE`; sets $val and $shift_by.
take_value() {
  local opt="$1" inline="$2" have_inline="$3" next="${4-}" have_next="$5"
  if [ "$have_inline" = 1 ]; then
    val="$inline"; shift_by=1
  elif [ "$have_next" = 1 ]; then
    val="$next"; shift_by=2
  else
    die_usage "$opt needs a value"
  fi
  [ -n "$val" ] || die_usage "$opt needs a non-empty value"
}

file="" shards="" out="" shard_root="" bin="" partition="" time_limit="" cpus=""
max_parallel="" job_name="" dry_run=0
sets=() sbatch_extra=()
while [ $# -gt 0 ]; do
  arg="$1" opt="$1" inline="" have_inline=0
  case "$arg" in
    --*=*) opt="${arg%%=*}"; inline="${arg#*=}"; have_inline=1 ;;
  esac
  have_next=0; [ $# -ge 2 ] && have_next=1
  case "$opt" in
    -h|--help) usage; exit 0 ;;
    --dry-run) [ "$have_inline" = 0 ] || die_usage "--dry-run takes no value"; dry_run=1; shift; continue ;;
    -n|--shards|-o|--out|--shard-root|--hydra-exp|--set|-p|--partition|-t|--time|\
    -c|--cpus-per-task|--max-parallel|--job-name|--sbatch-arg)
      take_value "$opt" "$inline" "$have_inline" "${2-}" "$have_next" ;;
    -*) die_usage "unknown option $opt" ;;
    *)
      [ -z "$file" ] || die_usage "one experiment file only (got '$file' and '$arg')"
      file="$arg"; shift; continue ;;
  esac
  case "$opt" in
    -n|--shards) shards="$val" ;;
    -o|--out) out="$val" ;;
    --shard-root) shard_root="$val" ;;
    --hydra-exp) bin="$val" ;;
    --set) sets+=("$val") ;;
    -p|--partition) partition="$val" ;;
    -t|--time) time_limit="$val" ;;
    -c|--cpus-per-task) cpus="$val" ;;
    --max-parallel) max_parallel="$val" ;;
    --job-name) job_name="$val" ;;
    --sbatch-arg) sbatch_extra+=("$val") ;;
  esac
  shift "$shift_by"
done

is_count() { [[ "$1" =~ ^[1-9][0-9]*$ ]]; }

[ -n "$file" ] || die_usage "missing the experiment FILE"
[ -n "$shards" ] || die_usage "missing --shards N"
[ -n "$out" ] || die_usage "missing --out DIR"
is_count "$shards" || die_usage "--shards must be a whole number >= 1 (got '$shards')"
[ -z "$cpus" ] || is_count "$cpus" || die_usage "--cpus-per-task must be a whole number >= 1 (got '$cpus')"
[ -z "$max_parallel" ] || is_count "$max_parallel" || die_usage "--max-parallel must be a whole number >= 1 (got '$max_parallel')"
[ -f "$file" ] || die_usage "experiment file '$file' does not exist"
for s in ${sets[@]+"${sets[@]}"}; do
  [[ "$s" == *=* ]] || die_usage "--set needs KEY=VALUE (got '$s')"
done

if [ -z "$bin" ]; then
  if [ -n "${HYDRA_EXP:-}" ]; then
    bin="$HYDRA_EXP"
  else
    bin="${CARGO_TARGET_DIR:-$repo/target}/release/hydra-exp"
  fi
fi
[ -x "$bin" ] || die_usage "hydra-exp binary '$bin' is not executable (cargo build --release, or --hydra-exp PATH)"

# Tasks run elsewhere and in another working directory: every path they see is absolute.
abs() { realpath -m -- "$1"; }
file="$(abs "$file")"
out="$(abs "$out")"
bin="$(abs "$bin")"
shard_root="$(abs "${shard_root:-${out%/}.shards}")"
[ "$shard_root" != "$out" ] || die_usage "--shard-root must differ from --out"
case "$shard_root/" in "$out"/*) die_usage "--shard-root must not be inside --out" ;; esac
[ -n "$job_name" ] || job_name="hydra-$(basename "${file%.*}")"

# Check the experiment (and the overrides) here, not in N failing tasks.
set_args=()
for s in ${sets[@]+"${sets[@]}"}; do set_args+=(--set "$s"); done
if ! "$bin" validate "$file" ${set_args[@]+"${set_args[@]}"} >/dev/null; then
  die_usage "'$file' does not validate (see above)"
fi

staged_bin="$shard_root/bin/hydra-exp"
common=(--parsable --job-name "$job_name")
[ -z "$partition" ] || common+=(--partition "$partition")
[ -z "$time_limit" ] || common+=(--time "$time_limit")
common+=(${sbatch_extra[@]+"${sbatch_extra[@]}"})

array_spec="0-$((shards - 1))"
[ -z "$max_parallel" ] || array_spec+="%$max_parallel"
array_cmd=(sbatch "${common[@]}" --array "$array_spec" --cpus-per-task "${cpus:-1}"
  --output "$shard_root/logs/shard-%A_%a.log"
  "$here/shard-task.sh" "$staged_bin" "$file" "$shards" "$shard_root" ${set_args[@]+"${set_args[@]}"})
merge_cmd_tail=(--kill-on-invalid-dep=yes --cpus-per-task 1
  --output "$shard_root/logs/merge-%j.log"
  "$here/merge-task.sh" "$staged_bin" "$shards" "$shard_root" "$out")

if [ "$dry_run" = 1 ]; then
  printf '# would copy %q to %q, then run:\n' "$bin" "$staged_bin"
  printf '%q ' "${array_cmd[@]}"; printf '\n'
  printf '%q ' sbatch "${common[@]}" --dependency "afterok:ARRAY_JOB_ID" "${merge_cmd_tail[@]}"
  printf 'ARRAY_JOB_ID\n'
  exit 0
fi

command -v sbatch >/dev/null || { echo "$(basename "$0"): sbatch not found (is Slurm installed?)" >&2; exit 1; }
mkdir -p "$shard_root/bin" "$shard_root/logs" "$shard_root/status"
# Copy then rename: a task starting now never sees a half-written binary.
cp -- "$bin" "$staged_bin.tmp.$$"
mv -f -- "$staged_bin.tmp.$$" "$staged_bin"

array_id="$("${array_cmd[@]}")" || { echo "$(basename "$0"): sbatch of the array failed" >&2; exit 1; }
array_id="${array_id%%;*}"
merge_id="$(sbatch "${common[@]}" --dependency "afterok:$array_id" \
  "${merge_cmd_tail[@]}" "$array_id")" || {
  echo "$(basename "$0"): sbatch of the merge job failed; cancelling array $array_id" >&2
  scancel "$array_id" 2>/dev/null || true
  exit 1
}
merge_id="${merge_id%%;*}"

summary="$(printf 'array_job=%s\nmerge_job=%s\nshards=%s\nshard_root=%s\nout=%s\nfile=%s\nsubmitted=%s\n' \
  "$array_id" "$merge_id" "$shards" "$shard_root" "$out" "$file" "$(date -u +%Y-%m-%dT%H:%M:%SZ)")"
# status.sh reads this to know which submission the status files must belong to.
printf '%s\n' "$summary" >"$shard_root/submission.tmp.$$"
mv -f -- "$shard_root/submission.tmp.$$" "$shard_root/submission"
printf '%s\n' "$summary"
{
  echo "watch:  squeue -j $array_id,$merge_id"
  echo "status: $here/status.sh $(printf '%q' "$shard_root")"
} >&2
