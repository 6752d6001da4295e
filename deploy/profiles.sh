#!/usr/bin/env bash
# Each robot profile's robots in simulated games beside the real 2016 game: G refereed 5v5
# games of 2 × H s a profile (default 20 and 120), dynpush against itself, both teams of the
# profile; each profile's lab report through `dynpush stats`, as the real game's RefBox logs.
# Prints one Markdown table.
#
#   deploy/profiles.sh [G] [H]
#
# The JSON of each profile (its report and its statistics) stays in target/profiles/.
set -euo pipefail
cd "$(dirname "$0")/.."
G=${1:-20}
H=${2:-120}
# DYNPUSH_BIN: a binary to measure (default: this checkout's release build, built now).
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
out=target/profiles
mkdir -p "$out"
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 $G $H -->"
"$bin" stats --json data/msl-refbox/robocup2016-20160703_155014.zip >"$out/robocup2016.stats.json"
profiles="default falcons-2022 robotsports-mra cambada-2015"
for p in $profiles; do
  "$bin" eval --json --match deploy/scenarios/match-5v5.toml --matches "$G" --half-s "$H" \
    --profile "$p" >"$out/$p.json"
  "$bin" stats --json "$out/$p.json" >"$out/$p.stats.json"
done
python3 - "$out" $profiles <<'PY'
import json, sys
out, profiles = sys.argv[1], sys.argv[2:]
def spread(t, k):
    s = t[k]
    return "%.2f / %.2f / %.2f" % (s["p50"], s["p90"], s["p99"])
print("| | time in play | restarts a minute | speed reported p50 / p90 / p99 (m/s) | from poses p99 | acceleration p90 (m/s²) | goals a minute in play | shots, goals |")
print("|---|---|---|---|---|---|---|---|")
real = json.load(open(f"{out}/robocup2016.stats.json"))
f, a = real["flow"], real["teams"][0]
print(f"| RoboCup 2016, Tech United's reports | {f['in_play_s']:.0f} s of {f['span_s'] / 60:.0f} min logged "
      f"| {real['restarts_per_min']:.1f} | {spread(a, 'speed_reported_mps')} | {a['speed_from_poses_mps']['p99']:.2f} "
      f"| {a['accel_reported_mps2']['p90']:.2f} | {real['goals_per_min']:.2f} | —, {sum(f['goals'])} |")
for p in profiles:
    s, e = json.load(open(f"{out}/{p}.stats.json")), json.load(open(f"{out}/{p}.json"))
    f, t = s["flow"], s["teams"][0]
    goals = sum(sum(g["score"]) for g in e["games"])
    shots = e["a"]["shots"] + e["b"]["shots"]
    print(f"| {p}, {len(e['games'])} games | {f['in_play_s']:.0f} s of {f['span_s']:.0f} s ({100 * f['in_play_s'] / f['span_s']:.0f} %) "
          f"| {s['restarts_per_min']:.1f} | {spread(t, 'speed_reported_mps')} | {t['speed_from_poses_mps']['p99']:.2f} "
          f"| {t['accel_reported_mps2']['p90']:.2f} | {s['goals_per_min']:.3f} | {shots}, {goals} ({100 * goals / max(shots, 1):.0f} %) |")
PY
