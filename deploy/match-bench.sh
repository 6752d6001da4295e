#!/usr/bin/env bash
# Multi-process match benchmark (issue 4): N real matches of the no-obstacle push (sim server +
# two robot daemons over zenoh), N more at 30 % injected team-bus loss, the 4-daemon load
# case, and (issue 12) F whole 5v5 games as processes (sim, RefBox emulator, 2 base stations,
# 10 daemons) for the motion loops beside a bare 1 kHz sleep loop measured in the same runs,
# under the default scheduler and (as root) again with the motion threads under SCHED_FIFO,
# each with where the CPU went: how busy the cores were and how long a motion loop waited
# for one at each wake-up (the summary's resources[].threads, from the kernel's schedstat).
# The live view is off here (`--no-view`); deploy/record-bench.sh measures what it and the
# recorder cost.
#
#   deploy/match-bench.sh [N] [F]    (defaults N = 20, about 10 s per match; F = 3 games of
#                                     2 × 30 s; N = 0 runs the 5v5 games alone)
#
# As root it runs itself inside a private network namespace (nothing can leave the machine);
# otherwise on 127.0.0.1 with the loopback config (explicit endpoints, no multicast).
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-20}
F=${2:-3}
source deploy/lib/private-netns.sh && rerun_in_private_netns "$0" "$@"
cargo build --release --quiet
bin=target/release/dynpush
out=target/match-bench
rm -rf "$out" && mkdir -p "$out"

for s in $(seq 1 "$N"); do
  echo "match $s of $N (and again at 30 % loss)" >&2
  "$bin" match --port 0 --no-view --json --seed "$s" >"$out/clean-$s.json" 2>/dev/null || echo '{}' >"$out/clean-$s.json"
  "$bin" match --port 0 --no-view --json --seed "$s" --loss 0.3 >"$out/loss-$s.json" 2>/dev/null || echo '{}' >"$out/loss-$s.json"
done
for k in $(seq 1 "$F"); do
  echo "5v5 game $k of $F" >&2
  "$bin" match --port 0 --no-view --json --format 5v5 --half-s 30 --seed "$k" --sample-s 10 \
    >"$out/five-$k.json" 2>/dev/null || echo '{}' >"$out/five-$k.json"
  if [ "$(id -u)" = 0 ]; then
    echo "5v5 game $k of $F, motion threads under SCHED_FIFO" >&2
    "$bin" match --port 0 --no-view --json --format 5v5 --half-s 30 --seed "$k" --sample-s 10 \
      --rt-priority 20 >"$out/five-rt-$k.json" 2>/dev/null || echo '{}' >"$out/five-rt-$k.json"
  fi
done
for k in $(seq 1 $(( N > 0 ? 3 : 0 ))); do
  "$bin" match --port 0 --no-view --json --full --seed "$k" --scenario deploy/scenarios/match-four-robots.toml \
    >"$out/four-$k.json" 2>/dev/null || echo '{}' >"$out/four-$k.json"
  "$bin" match --port 0 --no-view --json --full --seed "$k" --rt-priority 20 \
    --scenario deploy/scenarios/match-four-robots.toml >"$out/four-rt-$k.json" 2>/dev/null || echo '{}' >"$out/four-rt-$k.json"
done

echo "results kept in $out/" >&2
python3 - "$out" "$N" <<'PY'
import glob, json, os, sys
d, n = sys.argv[1], int(sys.argv[2])
def load(pattern):
    runs = []
    for p in sorted(glob.glob(os.path.join(d, pattern))):
        try:
            runs.append(json.load(open(p)))
        except ValueError:
            runs.append({})
    return runs
clean, lossy = load("clean-*.json"), load("loss-*.json")
if n:
    scored = sum(1 for r in clean if (r.get("push_successes") or 0) >= 1)
    machine = next((r["machine"] for r in clean if "machine" in r), {})
    print(f"machine: {machine.get('cpu','?')}, {machine.get('cores','?')} cores")
    print(f"no-obstacle push, {n} multi-process matches: scored in {scored}/{n} ({100*scored/n:.0f} %)")
    decided = sum(1 for r in lossy if r.get("push_attempts") and len(r.get("outcomes", [])) == r["push_attempts"])
    scored_l = sum(1 for r in lossy if (r.get("push_successes") or 0) >= 1)
    aborts = sum(sum((x.get("aborts") or 0) for x in r.get("robots", [])) for r in lossy)
    rates = [x["bus"]["loss_rate"] for r in lossy for x in r.get("robots", []) if x.get("bus")]
    print(f"30 % injected loss, {n} matches: every attempt decided in {decided}/{n}, scored in {scored_l}/{n}, "
          f"{aborts} handshake aborts in all, measured loss {100*sum(rates)/max(len(rates),1):.1f} %")
    lat = [x["bus"]["latency_p99_ms"] for r in clean for x in r.get("robots", []) if x.get("bus")]
    sens = [x["bus"]["sensor_latency_p99_ms"] for r in clean for x in r.get("robots", []) if x.get("bus")]
    bw = [x["bus"]["bytes_per_s"] for r in clean for x in r.get("robots", []) if x.get("bus")]
    if lat:
        lat.sort(); sens.sort()
        print(f"team bus at 10 Hz: {max(bw):.0f} B/s per robot at most (payload); share latency p99 "
              f"median {lat[len(lat)//2]:.2f} ms (worst {lat[-1]:.2f}); sim->robot frame latency p99 "
              f"median {sens[len(sens)//2]:.2f} ms (worst {sens[-1]:.2f})")
five = load("five-[0-9]*.json")
if five and not n:
    machine = next((r["machine"] for r in five if "machine" in r), {})
    print(f"machine: {machine.get('cpu','?')}, {machine.get('cores','?')} cores")
def cpu(r):
    """The cores' busy share and the motion threads' own tick and run-queue wait per wake-up."""
    threads = [t for c in r.get("resources", []) for t in c.get("threads", [])]
    motion = [t for t in threads if t["group"] == "motion"]
    core_s = r.get("wall_time_s", 0.0) * (r.get("machine") or {}).get("cores", 0)
    if not motion or not core_s:
        return "", "", ""
    slices = max(sum(t["slices"] for t in motion), 1)
    busy = 100 * sum(t["cpu_s"] for t in threads) / core_s
    return (f"{busy:.0f} %", f"{1e6 * sum(t['cpu_s'] for t in motion) / slices:.1f}",
            f"{1e6 * sum(t['run_wait_s'] for t in motion) / slices:.0f}")
for label, runs in (("default scheduler", five), ("motion under SCHED_FIFO 20", load("five-rt-*.json"))):
    if not runs:
        continue
    print(f"\n5v5 games as processes (sim, RefBox emulator, 2 base stations, 10 daemons), {len(runs)} of 2 × 30 s, {label}:")
    print("| run | score | flow ok | motion Hz min | ticks skipped | late p99 µs max (robots) | bare late p99 µs | ratio | work p99 µs max | work max µs max | cores busy | motion tick µs | wait per wake-up µs |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for i, r in enumerate(runs, 1):
        ms = [x.get("motion") or {} for x in r.get("robots", [])]
        ms = [m for m in ms if m]
        if not ms:
            print(f"| {i} | failed | | | | | | | | | | | |")
            continue
        bare = r.get("bare_loop", {}).get("late_p99_us", 0.0)
        worst = max(m["late_p99_us"] for m in ms)
        cmds = (r.get("referee") or {}).get("commands") or []
        flow = [c for c in cmds if c in ("FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME")]
        ok = flow == ["FIRST_HALF", "HALF_TIME", "SECOND_HALF", "END_GAME"]
        print(f"| {i} | {r.get('score')} | {ok} | {min(m['hz'] for m in ms):.1f} | {sum(m.get('skipped', 0) for m in ms)} | "
              f"{worst:.0f} | {bare:.0f} | {worst / max(bare, 1e-9):.2f} | {max(m['work_p99_us'] for m in ms):.0f} | "
              f"{max(m['work_max_us'] for m in ms):.0f} | {' | '.join(cpu(r))} |")
for label, runs in (("SCHED_OTHER", load("four-[0-9]*.json")), ("SCHED_FIFO 20", load("four-rt-*.json"))):
    if not runs:
        continue
    print(f"\n4 robot daemons + sim, {label} ({len(runs)} matches of 12 s):")
    print("| run | loop | Hz | late p50 µs | late p99 µs | late max µs | overruns | skipped |")
    print("|---|---|---|---|---|---|---|---|")
    for i, r in enumerate(runs, 1):
        rows = [("bare sleep loop", r.get("bare_loop", {})), ("sim world", r.get("sim", {}).get("world_loop") or {})]
        rows += [(f"motion {x['name']}", x.get("motion") or {}) for x in r.get("robots", [])]
        for name, m in rows:
            if not m:
                continue
            print(f"| {i} | {name} | {m['hz']:.1f} | {m['late_p50_us']:.0f} | {m['late_p99_us']:.0f} | "
                  f"{m['late_max_us']:.0f} | {m['overruns']} | {m.get('skipped', 0)} |")
PY
