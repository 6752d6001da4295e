#!/usr/bin/env bash
# The lab on the engines against one machine: a drill of T trials and G refereed games (halves of
# H s), each run whole with `dynpush eval`, then in 1, 3 and 7 shards on a single-node Slurm
# (deploy/slurm/local.sh) and on a local Ray, merged, and compared with the whole run, timing
# fields aside. Prints a Markdown table: wall time and whether the merge is identical.
#
#   deploy/engines-bench.sh [T] [G] [H]          (default 500 40 60)
#
# Runs inside deploy/sandbox.sh (a network namespace of its own). Needs root, slurm-wlm, munge,
# and DYNPUSH_RAY_PYTHON (a Python with ray) for the Ray rows. DYNPUSH_BIN: the binary.
set -euo pipefail
cd "$(dirname "$0")/.."
T=${1:-500}
G=${2:-40}
H=${3:-60}
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
bin=$(realpath "$bin")
if [ -z "${DYNPUSH_IN_SANDBOX:-}" ]; then
  exec env DYNPUSH_IN_SANDBOX=1 DYNPUSH_BIN="$bin" deploy/sandbox.sh bash "$0" "$@"
fi
py=${DYNPUSH_RAY_PYTHON:-python3}
work=$(mktemp -d)
cluster=$work/cluster
deploy/slurm/local.sh up "$cluster" >/dev/null
trap 'deploy/slurm/local.sh down "$cluster"; rm -rf "$work"' EXIT
export SLURM_CONF=$cluster/slurm.conf DYNPUSH_BIN=$bin RAY_USAGE_STATS_ENABLED=0
strip='
import json, sys
T = {"wall_time_s", "trials_per_s", "realtime_factor", "threads", "realtime_per_core"}
def s(v):
    if isinstance(v, dict): return {k: s(x) for k, x in v.items() if k not in T}
    if isinstance(v, list): return [s(x) for x in v]
    return v
a, b = (s(json.load(open(p))) for p in sys.argv[1:3])
print("identical" if a == b else "DIFFERENT")'
now() { date +%s.%N; }
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 $T $G $H -->"
echo "| run | engine | shards | wall s | merged vs whole |"
echo "|---|---|---|---|---|"
for run in drill games; do
  if [ $run = drill ]; then
    args=(--scenario deploy/scenarios/push-two-obstacles.toml --trials "$T")
    label="drill, $T trials"
  else
    args=(--match deploy/scenarios/match-5v5.toml --matches "$G" --half-s "$H" --planner-b nopush)
    label="5v5, $G games of 2 × $H s"
  fi
  t0=$(now)
  "$bin" eval "${args[@]}" --json >"$work/$run-whole.json"
  printf '| %s | one machine (eval) | — | %.1f | — |\n' "$label" "$(awk "BEGIN {print $(now) - $t0}")"
  for n in 1 3 7; do
    out=$work/$run-slurm-$n
    t0=$(now)
    SUBMIT_WAIT=1 deploy/slurm/submit.sh eval "$out" "$n" "${args[@]}" >/dev/null
    printf '| %s | Slurm | %d | %.1f | %s |\n' "$label" "$n" "$(awk "BEGIN {print $(now) - $t0}")" \
      "$(python3 -c "$strip" "$work/$run-whole.json" "$out/report.json")"
  done
  if "$py" -c 'import ray' 2>/dev/null; then
    for n in 1 3 7; do
      out=$work/$run-ray-$n
      t0=$(now)
      "$py" deploy/ray/lab.py eval "$out" "$n" "${args[@]}" >/dev/null 2>"$work/ray.err" \
        || { tail -5 "$work/ray.err" >&2; exit 1; }
      printf '| %s | Ray | %d | %.1f | %s |\n' "$label" "$n" "$(awk "BEGIN {print $(now) - $t0}")" \
        "$(python3 -c "$strip" "$work/$run-whole.json" "$out/report.json")"
    done
  fi
done
