#!/usr/bin/env bash
# The merge after a lab run's or a sweep's array: every part below OUT into OUT/report.json and
# OUT/report.txt (and, with a PLOT path, a drill's plot or a sweep's heat map). submit.sh submits
# it with --dependency=afterok on the array, so it runs once every task has ended well.
#
#   sbatch --dependency=afterok:JOB deploy/slurm/merge.sbatch OUT [PLOT.svg]
#SBATCH --job-name=dynpush-merge
#SBATCH --cpus-per-task=1
#SBATCH --output=dynpush-merge-%j.log
set -euo pipefail
out=${1:?usage: merge.sbatch OUT [PLOT.svg]}
bin=${DYNPUSH_BIN:-dynpush}
"$bin" merge "$out" --json >"$out/report.json"
if [ -n "${2:-}" ]; then
  "$bin" merge "$out" --plot "$2" >"$out/report.txt"
else
  "$bin" merge "$out" >"$out/report.txt"
fi
cat "$out/report.txt"
