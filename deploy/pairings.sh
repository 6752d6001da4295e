#!/usr/bin/env bash
# The five-a-side pairings: whole refereed games headless, sides swapped every other game,
# 2 × H s each (default 120), G games a pairing (default 200; dynpush against itself G/2).
# Prints two Markdown tables: the pairings, and what became of each side's pushes.
#
#   deploy/pairings.sh [G] [H]
#
# The pairings run one after another on every core; the JSON of each stays in target/pairings/.
set -euo pipefail
cd "$(dirname "$0")/.."
G=${1:-200}
H=${2:-120}
# DYNPUSH_BIN: a binary to measure (default: this checkout's release build, built now).
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
out=target/pairings
mkdir -p "$out"
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 $G $H -->"
for pair in "dynpush report2014 $G" "dynpush nopush $G" "dynpush dynpush $((G / 2))"; do
  set -- $pair
  "$bin" eval --json --match deploy/scenarios/match-5v5.toml --matches "$3" --half-s "$H" \
    --planner-a "$1" --planner-b "$2" >"$out/$1-vs-$2.json"
done
python3 - "$out" <<'PY'
import json, os, sys
out = sys.argv[1]
rows = [("dynpush", "report2014"), ("dynpush", "nopush"), ("dynpush", "dynpush")]
print("| A vs B | games | goals A–B | goal diff a game (95 %) | wins A/draw/B | shots A / B | pushes scored/tried A, B | declined A, B | role conflicts A / B | stuck | × real time per core |")
print("|---|---|---|---|---|---|---|---|---|---|---|")
fates = []
for a, b in rows:
    r = json.load(open(os.path.join(out, f"{a}-vs-{b}.json")))
    A, B = r["a"], r["b"]
    lo, hi = r["goal_difference_ci95"]
    push = lambda s: "%d/%d" % (s["pushes_scored"], s["pushes_tried"]) if s["setup"] != "nopush" else "—"
    decl = lambda s: str(s["pushes_declined"]) if s["setup"] != "nopush" else "—"
    print("| %s vs %s | %d | %d–%d | %+.3f (%+.2f … %+.2f) | %d/%d/%d | %d / %d | %s, %s | %s, %s | %.1f / %.1f per min | %d | %.1f |" % (
        a, b, r["matches"], A["goals"], B["goals"], r["goal_difference"], lo, hi,
        r["wins_a"], r["draws"], r["wins_b"], A["shots"], B["shots"], push(A), push(B),
        decl(A), decl(B), A["role_conflicts_per_min"], B["role_conflicts_per_min"], r["stuck"],
        r["realtime_per_core"]))
    for side, s in (("a", A), ("b", B)):
        if s["setup"] != "nopush" and (side == "a" or a != b):
            fates.append((f"{a} vs {b}: {s['setup']}", s))
print()
names = ["intercepted", "pass_lost", "not_met", "saved", "blocked", "pushed_out", "pushed_lost", "scored"]
print("| side | pushes tried | " + " | ".join(names) + " | goals within 8 s |")
print("|---|---|" + "---|" * len(names) + "---|")
for label, s in fates:
    f = s["push_fates"]
    print("| %s | %d | %s | %d |" % (label, s["pushes_tried"], " | ".join(str(f.get(n, 0)) for n in names), s["pushes_scored"]))
PY
