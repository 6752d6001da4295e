#!/usr/bin/env bash
# Fault benchmark (issue 11): N real refereed matches of the no-obstacle push per loss level
# 0 / 10 / 30 / 50 %, each robot in its own network namespace on a bridge and the team group's
# datagrams dropped by nftables in every robot's namespace (real packets, deploy/netns-team.sh);
# the same levels again with the daemons' own injection (--loss) for comparison; then the
# partner's reaction to a kill, a freeze and a partition (the team_net test, repeated R times).
# Prints a table and writes an SVG of success and time-to-decision against loss.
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

for pct in 0 10 30 50; do
  for s in $(seq 1 "$N"); do
    echo "loss $pct %: match $s of $N, real drop, then injected" >&2
    for r in A1 A2; do deploy/netns-team.sh drop dp- "$r" "$pct"; done
    "$bin" match --port 0 --json --seed "$s" --netns dp- --host-addr 10.77.0.254 --team-port 7450 \
      >"$out/real-$pct-$s.json" 2>/dev/null || echo '{}' >"$out/real-$pct-$s.json"
    for r in A1 A2; do deploy/netns-team.sh heal dp- "$r"; done
    "$bin" match --port 0 --json --seed "$s" --netns dp- --host-addr 10.77.0.254 --team-port 7450 \
      --loss "0.$(printf '%02d' "$pct")" >"$out/injected-$pct-$s.json" 2>/dev/null \
      || echo '{}' >"$out/injected-$pct-$s.json"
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
levels = [0, 10, 30, 50]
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
print("| loss | real drop: scored | decided | measured loss | time to decision mean / p90 | injected --loss: scored | measured loss | time to decision mean / p90 |")
print("|---|---|---|---|---|---|---|---|")
table = {}
for pct in levels:
    a, b = stats(runs("real", pct)), stats(runs("injected", pct))
    table[pct] = (a, b)
    print(f"| {pct} % | {a['scored']}/{a['n']} ({100*a['scored']/max(a['n'],1):.0f} %) | {a['decided']}/{a['n']} | "
          f"{100*a['measured_loss']:.1f} % | {a['ttd_mean']:.2f} / {a['ttd_p90']:.2f} s | "
          f"{b['scored']}/{b['n']} ({100*b['scored']/max(b['n'],1):.0f} %) | {100*b['measured_loss']:.1f} % | "
          f"{b['ttd_mean']:.2f} / {b['ttd_p90']:.2f} s |")
allruns = [r for pct in levels for m in ("real", "injected") for r in runs(m, pct)]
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
def x(p): return L + p / 50 * (W - 2 * L)
def y1(f): return H - B - f * (H - 2 * B)
tmax = max([max(a["ttd_mean"], b["ttd_mean"]) for a, b in table.values() if a["ttd_mean"] == a["ttd_mean"]] + [1.0])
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
svg.append(line([(p, t[0]["scored"] / max(t[0]["n"], 1)) for p, t in table.items()], y1, "#1565c0"))
svg.append(line([(p, t[1]["scored"] / max(t[1]["n"], 1)) for p, t in table.items()], y1, "#1565c0", 'stroke-dasharray="5,4"'))
svg.append(line([(p, t[0]["ttd_mean"]) for p, t in table.items()], y2, "#c62828"))
svg.append(line([(p, t[1]["ttd_mean"]) for p, t in table.items()], y2, "#c62828", 'stroke-dasharray="5,4"'))
svg.append(f'<text x="{W/2:.0f}" y="{H-8}" text-anchor="middle">team-group loss (solid: real nftables drop; dashed: in-daemon --loss)</text>')
svg.append(f'<text x="{L}" y="{B-10}" fill="#1565c0">pushes scored</text>')
svg.append(f'<text x="{W-L}" y="{B-10}" fill="#c62828" text-anchor="end">mean time START → verdict</text>')
svg.append("</svg>")
open(os.path.join(d, "fault-bench.svg"), "w").write("\n".join(svg))
print(f"curve: {os.path.join(d, 'fault-bench.svg')}")
PY
