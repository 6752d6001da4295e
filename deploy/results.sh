#!/usr/bin/env bash
# Regenerates README's results table: every report experiment with every planner, 500 trials
# each (override with TRIALS=N), dynpush also at 10 % and 30 % team-message loss. Prints
# Markdown, then the merged worldmodel's errors. Takes about 20 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS=${TRIALS:-500}
# DYNPUSH_BIN: a binary to measure (default: this checkout's release build, built now).
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 -->"
cell() {
  "$bin" eval --json --trials "$TRIALS" --scenario "deploy/scenarios/$1.toml" --planner "$2" --loss "${3:-0}" |
    python3 -c 'import json,sys; r=json.load(sys.stdin); lo,hi=r["wilson95"]; p=r["success_rate"]; print("%.1f %% [%.0f–%.0f]" % (100*p, 100*lo, 100*hi), end="")'
}
echo "| experiment (report figure) | report | report2013 | report2014 | dynpush | dynpush, 10 % loss | dynpush, 30 % loss | report2014-fixed (diagnostic) |"
echo "|---|---|---|---|---|---|---|---|"
while IFS='|' read -r scn label figure; do
  printf '| %s | %s | %s | %s | %s | %s | %s | %s |\n' "$label" "$figure" \
    "$(cell "$scn" report2013)" "$(cell "$scn" report2014)" "$(cell "$scn" dynpush)" \
    "$(cell "$scn" dynpush 0.1)" "$(cell "$scn" dynpush 0.3)" "$(cell "$scn" report2014-fixed)"
done <<'ROWS'
push-no-obstacles|no obstacles (Fig. 4.1)|100 % (20)
push-two-obstacles|two obstacles either side of the pass line (Fig. 4.2)|90 % (20); old 60 %
push-pusher-path|obstacles in the pusher's path (Fig. 4.3–4.4)|80 % (30)
push-slow-balls|slow balls, no obstacles (§3.3)|old 20 % → new 100 % (10)
push-five-obstacles|five opponents (two by the pass line, a keeper, one by the pusher, one marking the passer)|—
ROWS
echo
# The merged worldmodel against each robot's own picture, judged against the world's truth.
echo "| drill, team-message loss | obstacles: own RMS, recall | merged RMS, recall | where own knows them: own vs merged RMS | ball: own RMS | merged RMS |"
echo "|---|---|---|---|---|---|"
for scn in push-two-obstacles push-five-obstacles; do
  for loss in 0 0.3; do
    "$bin" eval --json --trials "$TRIALS" --scenario "deploy/scenarios/$scn.toml" --loss "$loss" |
      python3 -c '
import json, sys
r = json.load(sys.stdin); w = r["worldmodel"]; cm = lambda k: 100 * w[k]["rms_m"]
print("| %s, %.0f %% | %.1f cm, %.1f %% | %.1f cm, %.1f %% | %.1f vs %.1f cm | %.1f cm | %.1f cm |" % (
    r["scenario"], 100 * r["loss"], cm("own_obstacles"), 100 * w["own_obstacles"]["recall"],
    cm("merged_obstacles"), 100 * w["merged_obstacles"]["recall"], cm("own_paired"), cm("merged_paired"),
    cm("own_ball"), cm("merged_ball")))'
  done
done
echo
"$bin" eval --trials "$TRIALS" --scenario deploy/scenarios/push-no-obstacles.toml | tail -n 1
