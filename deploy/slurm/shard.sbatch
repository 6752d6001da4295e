#!/usr/bin/env bash
# One shard of a lab run, as a task of a Slurm job array: task I of N runs
#   dynpush eval EVAL_ARGS... --shard I/N --out OUT
# and, requeued or resubmitted, resumes its own part file. submit.sh submits it.
#
#   sbatch --array=0-$((N-1)) deploy/slurm/shard.sbatch OUT N EVAL_ARGS...
#
# DYNPUSH_BIN: the dynpush binary every node runs (default: dynpush on the PATH).
#SBATCH --job-name=dynpush-shard
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=dynpush-shard-%A_%a.log
set -euo pipefail
out=${1:?usage: shard.sbatch OUT N EVAL_ARGS...}
n=${2:?usage: shard.sbatch OUT N EVAL_ARGS...}
shift 2
: "${SLURM_ARRAY_TASK_ID:?shard.sbatch runs as a task of a job array (sbatch --array=0-N-1)}"
exec "${DYNPUSH_BIN:-dynpush}" eval "$@" --json --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --shard "$SLURM_ARRAY_TASK_ID/$n" --out "$out" >/dev/null
