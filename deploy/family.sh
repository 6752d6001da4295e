#!/usr/bin/env bash
# The drill family (issue 14): every tuning drill and every held-out drill, 500 trials each
# (override with TRIALS=N), dynpush. Prints a Markdown table: successes over all trials and
# over the pushes tried (the passer declined the rest), the failure classes, the lab's speed.
set -euo pipefail
cd "$(dirname "$0")/.."
TRIALS=${TRIALS:-500}
# DYNPUSH_BIN: a binary to measure (default: this checkout's release build, built now).
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 -->"
echo "| set | drill | field | all trials | of the pushes tried | declined | failures | trials/s |"
echo "|---|---|---|---|---|---|---|---|"
for f in deploy/scenarios/family/*.toml deploy/scenarios/family/held-out/*.toml; do
  case "$f" in */held-out/*) set_name="held out" ;; *) set_name="tuning" ;; esac
  "$bin" eval --json --trials "$TRIALS" --scenario "$f" | SET="$set_name" FILE="$f" python3 -c '
import json, os, sys
r = json.load(sys.stdin)
field = "2023 (22 × 14 m)" if "2023" in r["scenario"] else "2014 (18 × 12 m)"
lo, hi = r["wilson95"]; alo, ahi = r["wilson95_attempted"]
fails = ", ".join("%s %d" % (k, v) for k, v in sorted(r["failures"].items()) if v) or "—"
print("| %s | `%s` | %s | %.1f %% [%.0f–%.0f] | %.1f %% [%.0f–%.0f] | %d | %s | %.1f |" % (
    os.environ["SET"], r["scenario"], field, 100 * r["success_rate"], 100 * lo, 100 * hi,
    100 * r["success_of_attempted"], 100 * alo, 100 * ahi, r["declined"], fails, r["trials_per_s"]))'
done
