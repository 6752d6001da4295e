#!/usr/bin/env bash
# One task of a sweep (one shard of one cell), as a task of a Slurm job array:
#   dynpush sweep SWEEP.toml --out OUT --task K
# and, requeued or resubmitted, resumes its own part file. submit.sh submits it.
#
#   sbatch --array=0-$(($(dynpush sweep SWEEP.toml --tasks) - 1)) deploy/slurm/sweep.sbatch SWEEP.toml OUT
#
# DYNPUSH_BIN: the dynpush binary every node runs (default: dynpush on the PATH).
#SBATCH --job-name=dynpush-sweep
#SBATCH --cpus-per-task=1
#SBATCH --requeue
#SBATCH --output=dynpush-sweep-%A_%a.log
set -euo pipefail
sweep=${1:?usage: sweep.sbatch SWEEP.toml OUT}
out=${2:?usage: sweep.sbatch SWEEP.toml OUT}
: "${SLURM_ARRAY_TASK_ID:?sweep.sbatch runs as a task of a job array}"
exec "${DYNPUSH_BIN:-dynpush}" sweep "$sweep" --out "$out" --task "$SLURM_ARRAY_TASK_ID" \
  --json --threads "${SLURM_CPUS_PER_TASK:-1}" >/dev/null
