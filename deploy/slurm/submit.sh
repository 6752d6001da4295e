#!/usr/bin/env bash
# Submits a lab run or a sweep to Slurm: a job array of shards, then a merge that waits for it
# (--dependency=afterok). Prints the two job ids; the merged report lands in OUT/report.json.
#
#   deploy/slurm/submit.sh eval OUT N EVAL_ARGS...      # e.g. ... eval runs/p 8 --match m.toml --matches 200
#   deploy/slurm/submit.sh sweep SWEEP.toml OUT [PLOT.svg]
#
# OUT must be on a file system every node sees. Slurm's own SBATCH_* variables choose the
# partition, account, time limit...; SUBMIT_WAIT=1 waits for the merge (sbatch --wait).
# DYNPUSH_BIN: the binary the nodes run (default: dynpush on the PATH).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${DYNPUSH_BIN:-dynpush}
export DYNPUSH_BIN=$bin
wait_flag=()
[ "${SUBMIT_WAIT:-0}" = 1 ] && wait_flag=(--wait)
mode=${1:?usage: submit.sh eval OUT N EVAL_ARGS... | submit.sh sweep SWEEP.toml OUT [PLOT.svg]}
shift
case $mode in
eval)
  out=$(realpath -m "${1:?OUT}")
  n=${2:?N}
  shift 2
  plot=""
  ;;
sweep)
  sweep=$(realpath "${1:?SWEEP.toml}")
  out=$(realpath -m "${2:?OUT}")
  plot=${3:-}
  n=$("$bin" sweep "$sweep" --tasks)
  ;;
*) echo "submit.sh: eval or sweep, not $mode" >&2; exit 2 ;;
esac
mkdir -p "$out"
# Tasks run in this directory (relative paths in EVAL_ARGS stay right); their logs go to OUT.
if [ "$mode" = eval ]; then
  array=$(sbatch --parsable --array="0-$((n - 1))" --output="$out/dynpush-shard-%A_%a.log" \
    "$here/shard.sbatch" "$out" "$n" "$@")
else
  array=$(sbatch --parsable --array="0-$((n - 1))" --output="$out/dynpush-sweep-%A_%a.log" \
    "$here/sweep.sbatch" "$sweep" "$out")
fi
echo "array $array: $n tasks"
merge_args=("$out")
[ -n "$plot" ] && merge_args+=("$(realpath -m "$plot")")
if [ ${#wait_flag[@]} -gt 0 ]; then
  echo "merge: waiting"
  sbatch --parsable "${wait_flag[@]}" --dependency="afterok:$array" --kill-on-invalid-dep=yes \
    --output="$out/dynpush-merge-%j.log" "$here/merge.sbatch" "${merge_args[@]}" || true
  # A failed task cancels the merge (its dependency can never be met): say which.
  if [ ! -s "$out/report.json" ]; then
    echo "submit.sh: no merged report; the tasks' logs:" >&2
    tail -n 3 "$out"/dynpush-*.log >&2 || true
    exit 1
  fi
else
  merge=$(sbatch --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
    --output="$out/dynpush-merge-%j.log" "$here/merge.sbatch" "${merge_args[@]}")
  echo "merge $merge: $out/report.json when the array has ended"
fi
