#!/usr/bin/env bash
# Fault benchmark (issues 11, 32): N real refereed matches of the no-obstacle push per loss level
# 0 / 30 / 50 / 70 %, each robot in its own network namespace on a bridge and the team group's
# datagrams dropped by nftables in every robot's namespace (real packets, deploy/netns-team.sh),
# independently and in bursts (an on/off pattern: everything dropped for runs of 0.5 s on
# average, exponentially distributed, the runs between them as long as the level needs); the
# same levels again with the daemons' own injection (--loss, and --loss-burst 5: Gilbert loss
# in runs of five shares on average); then the partner's reaction to a kill, a freeze and a
# partition (the team_net test, repeated R times). Prints a table and writes an SVG of success
# and time-to-decision against loss.
#
#   deploy/fault-bench.sh [N] [R]     (default N = 10 matches per level and mode, R = 3)
#
# Needs root (namespaces, nftables); runs itself inside a private network and mount namespace,
# so nothing reaches the machine's interfaces and nothing outlives it.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-10}
R=${2:-3}
if [ "$(id -u)" != 0 ]; then
  echo "fault-bench.sh needs root (network namespaces and nftables)" >&2
  exit 2
fi
if [ -z "${DYNPUSH_BENCH_NETNS:-}" ]; then
  cargo build --release --quiet
  cargo test --release --quiet --no-run --test team_net 2>/dev/null
  exec env DYNPUSH_BENCH_NETNS=1 unshare --net --mount --propagation private -- "$0" "$@"
fi
mkdir -p /run/netns
mount -t tmpfs none /run/netns
ip link set lo up
deploy/netns-team.sh up dp- A1 A2
bin=target/release/dynpush
out=target/fault-bench
rm -rf "$out" && mkdir -p "$out"

LEVELS="0 30 50 70"
# On/off bursts of real drop: every team datagram into both robots dropped for runs of mean
# 0.5 s, passed for runs of mean 0.5·(1-p)/p s (so the share dropped is p), until the file $2
# appears (checked after each run: it ends within one run of being asked).
on_off() {
  local pct=$1 stop=$2 seed=$3
  awk -v p="$pct" -v seed="$seed" 'BEGIN { srand(seed); while (1) {
      printf "%.3f %.3f\n", -log(1 - rand()) * 0.5, -log(1 - rand()) * 0.5 * (100 - p) / p;
      fflush() } }' 2>/dev/null |
    while read -r bad good && [ ! -e "$stop" ]; do
      for r in A1 A2; do deploy/netns-team.sh drop dp- "$r" 100; done
      sleep "$bad"
      for r in A1 A2; do deploy/netns-team.sh heal dp- "$r"; done
      sleep "$good"
    done
}
play() {
  local name=$1; shift
  "$bin" match --port 0 --json --netns dp- --host-addr 10.77.0.254 --team-port 7450 "$@" \
    >"$out/$name.json" 2>/dev/null || echo '{}' >"$out/$name.json"
}
for pct in $LEVELS; do
  for s in $(seq 1 "$N"); do
    echo "loss $pct %: match $s of $N: real drop, real on/off bursts, injected, injected bursts" >&2
    for r in A1 A2; do deploy/netns-team.sh drop dp- "$r" "$pct"; done
    play "real-$pct-$s" --seed "$s"
    for r in A1 A2; do deploy/netns-team.sh heal dp- "$r"; done
    if [ "$pct" -gt 0 ]; then
      rm -f "$out/stop"
      on_off "$pct" "$out/stop" "$s" & flapper=$!
      play "onoff-$pct-$s" --seed "$s"
      touch "$out/stop"
      wait "$flapper" || true
      for r in A1 A2; do deploy/netns-team.sh heal dp- "$r"; done
    else
      cp "$out/real-$pct-$s.json" "$out/onoff-$pct-$s.json"
    fi
    loss="0.$(printf '%02d' "$pct")"
    play "injected-$pct-$s" --seed "$s" --loss "$loss"
    play "burst-$pct-$s" --seed "$s" --loss "$loss" --loss-burst 5
  done
done
deploy/netns-team.sh down dp- A1 A2

# The reaction times: the networked test prints them; each run builds its own namespaces.
test_bin=$(ls -t target/release/deps/team_net-* | grep -v '\.d$' | head -1)
for k in $(seq 1 "$R"); do
  echo "reaction run $k of $R" >&2
  env -u DYNPUSH_TEST_IN_NETNS "$test_bin" --exact \
    a_partitioned_frozen_killed_and_restarted_robot_rejoins_with_no_manual_step --nocapture \
    --test-threads 1 2>/dev/null | grep -oE '(partition|freeze|kill|restart): .*' >"$out/reaction-$k.txt" || true
done

echo "results kept in $out/" >&2
python3 - "$out" "$N" <<'PY'
import glob, json, os, re, sys
d, n = sys.argv[1], int(sys.argv[2])
levels = [0, 30, 50, 70]
modes = [("real", "real drop"), ("onoff", "real on/off bursts"), ("injected", "--loss"), ("burst", "--loss --loss-burst 5")]
def runs(mode, pct):
    rs = []
    for p in sorted(glob.glob(os.path.join(d, f"{mode}-{pct}-*.json"))):
        try:
            rs.append(json.load(open(p)))
        except ValueError:
            rs.append({})
    return rs
def stats(rs):
    scored = sum(1 for r in rs if (r.get("push_successes") or 0) >= 1)
    decided = sum(1 for r in rs if r.get("push_attempts") and len(r.get("outcomes") or []) == r["push_attempts"])
    ttd = []
    for r in rs:
        start = r.get("play_started_s")
        for dec in r.get("decisions") or []:
            if start is not None:
                ttd.append(dec["verdict_s"] - start)
    ttd.sort()
    lost = sum(x["bus"]["lost"] for r in rs for x in r.get("robots", []) if x.get("bus"))
    heard = sum(x["bus"]["received"] for r in rs for x in r.get("robots", []) if x.get("bus"))
    return {
        "n": len(rs), "scored": scored, "decided": decided,
        "ttd_mean": sum(ttd) / len(ttd) if ttd else float("nan"),
        "ttd_p90": ttd[min(len(ttd) - 1, int(0.9 * len(ttd)))] if ttd else float("nan"),
        "measured_loss": lost / max(lost + heard, 1),
    }
machine = next((r["machine"] for p in glob.glob(os.path.join(d, "*.json"))
                for r in [json.load(open(p))] if r.get("machine")), {})
print(f"machine: {machine.get('cpu', '?')}, {machine.get('cores', '?')} cores")
print(f"{n} refereed matches per cell, no-obstacle push, robots in their own namespaces on a bridge")
print("| loss | mode | scored | decided | measured loss | time to decision mean / p90 |")
print("|---|---|---|---|---|---|")
table = {}
for pct in levels:
    for mode, label in modes:
        a = stats(runs(mode, pct))
        table[(mode, pct)] = a
        print(f"| {pct} % | {label} | {a['scored']}/{a['n']} ({100*a['scored']/max(a['n'],1):.0f} %) | "
              f"{a['decided']}/{a['n']} | {100*a['measured_loss']:.1f} % | "
              f"{a['ttd_mean']:.2f} / {a['ttd_p90']:.2f} s |")
allruns = [r for pct in levels for m, _ in modes for r in runs(m, pct)]
p99 = [x["motion"]["late_p99_us"] for r in allruns for x in r.get("robots", []) if x.get("motion")]
bare = [r["bare_loop"]["late_p99_us"] for r in allruns if r.get("bare_loop")]
ratio = [x["motion"]["late_p99_us"] / r["bare_loop"]["late_p99_us"] for r in allruns
         for x in r.get("robots", []) if x.get("motion") and r.get("bare_loop", {}).get("late_p99_us")]
if p99 and bare:
    print(f"motion loops: late p99 {min(p99):.0f}–{max(p99):.0f} µs; bare 1 kHz loop in the same runs "
          f"{min(bare):.0f}–{max(bare):.0f} µs; ratio ≤ {max(ratio):.2f}")
reactions = {}
for p in sorted(glob.glob(os.path.join(d, "reaction-*.txt"))):
    for line in open(p):
        m = re.match(r"(\w+): .*?(\d+) ms", line)
        if m:
            reactions.setdefault(line.split(":")[0] + ": " + re.sub(r"\d+ ms", "N ms", line.split(":", 1)[1].strip()), []).append(int(m.group(2)))
for k, v in reactions.items():
    print(f"{k}: {', '.join(str(x) for x in v)} (runs)")

# The curve: success (left axis) and mean time to decision (right axis) against loss.
W, H, L, B = 520, 300, 60, 40
def x(p): return L + p / 70 * (W - 2 * L)
def y1(f): return H - B - f * (H - 2 * B)
tmax = max([a["ttd_mean"] for a in table.values() if a["ttd_mean"] == a["ttd_mean"]] + [1.0])
def y2(t): return H - B - (t / tmax) * (H - 2 * B)
def line(vals, f, colour, dash=""):
    pts = " ".join(f"{x(p):.1f},{f(v):.1f}" for p, v in vals if v == v)
    return f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2" {dash}/>'
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="11">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<line x1="{L}" y1="{H-B}" x2="{W-L}" y2="{H-B}" stroke="black"/>',
       f'<line x1="{L}" y1="{B}" x2="{L}" y2="{H-B}" stroke="black"/>',
       f'<line x1="{W-L}" y1="{B}" x2="{W-L}" y2="{H-B}" stroke="black"/>']
for p in levels:
    svg.append(f'<text x="{x(p):.0f}" y="{H-B+15}" text-anchor="middle">{p} %</text>')
for f in (0, 0.5, 1):
    svg.append(f'<text x="{L-5}" y="{y1(f)+4:.0f}" text-anchor="end">{int(100*f)} %</text>')
svg.append(f'<text x="{W-L+5}" y="{y2(tmax)+4:.0f}">{tmax:.1f} s</text>')
svg.append(f'<text x="{W-L+5}" y="{y2(0)+4:.0f}">0 s</text>')
dashes = {"real": "", "onoff": 'stroke-dasharray="2,3"', "injected": 'stroke-dasharray="5,4"', "burst": 'stroke-dasharray="9,3,2,3"'}
for mode, _ in modes:
    svg.append(line([(p, table[(mode, p)]["scored"] / max(table[(mode, p)]["n"], 1)) for p in levels], y1, "#1565c0", dashes[mode]))
    svg.append(line([(p, table[(mode, p)]["ttd_mean"]) for p in levels], y2, "#c62828", dashes[mode]))
svg.append(f'<text x="{W/2:.0f}" y="{H-8}" text-anchor="middle">team-group loss (solid: nftables drop; dotted: its on/off bursts; dashed: --loss; dash-dot: --loss-burst 5)</text>')
svg.append(f'<text x="{L}" y="{B-10}" fill="#1565c0">pushes scored</text>')
svg.append(f'<text x="{W-L}" y="{B-10}" fill="#c62828" text-anchor="end">mean time START → verdict</text>')
svg.append("</svg>")
open(os.path.join(d, "fault-bench.svg"), "w").write("\n".join(svg))
print(f"curve: {os.path.join(d, 'fault-bench.svg')}")
PY
