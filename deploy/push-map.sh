#!/usr/bin/env bash
# The push's map (docs/src/results/push-map.md): the sweeps of the push's worth per robot profile
# and along the vision axes, run here (every core; resumed where they stopped), each cell merged,
# and one Markdown table a sweep: per cell the goal difference a game of dynpush against its
# opponent with its 95 % interval, the pushes tried/made/scored and their fates, and how the
# other side's keeper and nearest defender answered the pushes made.
#
#   deploy/push-map.sh [SWEEP...]      (default: profile-map vision)
#
# Parts and merges stay in target/sweeps/NAME/; a heat map of each in target/sweeps/NAME.svg.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then cargo build --release --quiet; bin=target/release/dynpush; fi
sweeps=${*:-profile-map vision}
echo "<!-- $(git rev-parse --short HEAD 2>/dev/null), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs) ($(nproc) cores), $0 $sweeps -->"
for s in $sweeps; do
  out=target/sweeps/$s
  "$bin" sweep "deploy/sweeps/$s.toml" --out "$out" >/dev/null
  "$bin" merge "$out" --plot "target/sweeps/$s.svg" >/dev/null
  python3 - "$out" <<'PY'
import glob, json, math, sys
out = sys.argv[1]
made_fates = ["scored", "saved", "blocked", "pushed_out", "pushed_lost"]
def rank(v, q):
    v = sorted(v)
    return v[min(max(math.ceil(q * len(v)), 1), len(v)) - 1] if v else None
def answer(rs):
    if not rs:
        return "—"
    moved = [r["target_moved_s"] for r in rs if r.get("target_moved_s") is not None]
    there = [r["ball_there_s"] for r in rs if r.get("ball_there_s") is not None]
    def in_time(r):
        a, b = r.get("reached_s"), r.get("ball_there_s")
        return a is not None and (b is None or a <= b)
    p50 = rank(moved, 0.5)
    return (f"moved {len(moved)}/{len(rs)}" + (f" (p50 {p50:.2f} s)" if p50 is not None else "")
            + f", in time {sum(map(in_time, rs))}/{len(rs)}"
            + (f", ball there p50 {rank(there, 0.5):.2f} s" if there else ""))
print("| cell | values | games | goal diff a game (95 %) | pushes tried / made / scored | fates | the other keeper | the other nearest defender |")
print("|---|---|---|---|---|---|---|---|")
for cell in sorted(glob.glob(f"{out}/cell-*")):
    games, values = {}, None
    for part in sorted(glob.glob(f"{cell}/part-*.jsonl")):
        lines = open(part).read().splitlines()
        head = json.loads(lines[0])
        values = head["spec"]["cell"]["values"]
        for line in lines[1:]:
            try:
                g = json.loads(line)["game"]
            except (ValueError, KeyError):
                continue
            games[g["index"]] = g["report"]
    diffs, tried, scored, fates, keeper, defender = [], 0, 0, {}, [], []
    for i in sorted(games):
        g = games[i]
        k = i % 2  # the first setup is team A in even games, team B in odd ones
        diffs.append(g["score"][k] - g["score"][1 - k])
        f = g["figures"][k]
        tried += f["pushes_tried"]
        scored += f["pushes_scored"]
        for name, n in f["push_fates"].items():
            fates[name] = fates.get(name, 0) + n
        for t in f["push_touches"]:
            if t.get("keeper_reaction"):
                keeper.append(t["keeper_reaction"])
            if t.get("defender_reaction"):
                defender.append(t["defender_reaction"])
    n = len(diffs)
    mean = sum(diffs) / max(n, 1)
    var = sum((d - mean) ** 2 for d in diffs) / (n - 1) if n > 1 else 0.0
    half = 1.96 * math.sqrt(var / max(n, 1))
    made = sum(fates.get(k, 0) for k in made_fates)
    fate_text = ", ".join(f"{k} {v}" for k, v in sorted(fates.items(), key=lambda x: -x[1]))
    at = ", ".join(f"{k} = {v}" for k, v in values)
    print(f"| {cell.rsplit('/', 1)[1]} | {at} | {n} | {mean:+.2f} ({mean - half:+.2f} … {mean + half:+.2f}) "
          f"| {tried} / {made} / {scored} | {fate_text or '—'} | {answer(keeper)} | {answer(defender)} |")
PY
done
