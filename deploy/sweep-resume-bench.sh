#!/usr/bin/env bash
# A sweep killed midway and resumed gives the summary of an uninterrupted one: runs SWEEP whole
# into one directory; then into another, kills it (SIGKILL, by its pid) once half of its games
# have been written, runs the same command again to the end, and compares the two merged
# summaries (timing fields aside). Prints the stamp, the times and the verdict.
#
#   deploy/sweep-resume-bench.sh [SWEEP.toml]      (default deploy/sweeps/resume-check.toml)
set -euo pipefail
cd "$(dirname "$0")/.."
sweep=${1:-deploy/sweeps/resume-check.toml}
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 $sweep -->"
records() { cat "$work/resumed"/cell-*/part-*.jsonl 2>/dev/null | grep -cE '^\{"(game|trial)"' || true; }
total=$("$bin" sweep "$sweep" --list | wc -l)
t0=$(date +%s.%N)
"$bin" sweep "$sweep" --out "$work/whole" --json >"$work/whole.json"
t1=$(date +%s.%N)
"$bin" sweep "$sweep" --out "$work/resumed" --json >/dev/null 2>&1 &
pid=$!
games=$(python3 -c "import tomllib,sys; t=tomllib.load(open(sys.argv[1],'rb')); n=1
for a in t['axis']: n*=len(a['values'])
print(n*t.get('games', t.get('trials', 0)))" "$sweep")
while kill -0 "$pid" 2>/dev/null && [ "$(records)" -lt $((games / 2)) ]; do sleep 0.5; done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
at_kill=$(records)
"$bin" sweep "$sweep" --out "$work/resumed" --json >"$work/resumed.json"
t2=$(date +%s.%N)
"$bin" merge "$work/resumed" --json >"$work/merged.json"
verdict=$(python3 - "$work/whole.json" "$work/resumed.json" "$work/merged.json" <<'PY'
import json, sys
T = {"wall_time_s", "trials_per_s", "realtime_factor", "threads", "realtime_per_core"}
def s(v):
    if isinstance(v, dict): return {k: s(x) for k, x in v.items() if k not in T}
    if isinstance(v, list): return [s(x) for x in v]
    return v
a, b, c = (s(json.load(open(p))) for p in sys.argv[1:4])
print("identical" if a == b == c else "DIFFERENT")
PY
)
echo "$total tasks, $games games; whole run $(awk "BEGIN {printf \"%.0f\", $t1 - $t0}") s; killed at $at_kill games written, resumed to the end ($(awk "BEGIN {printf \"%.0f\", $t2 - $t1}") s in all); resumed and merged summaries vs the whole run: $verdict"
[ "$verdict" = identical ]
