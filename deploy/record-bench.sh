#!/usr/bin/env bash
# What watching and recording cost (issue 13): R rounds of three 5v5 games as processes (sim,
# RefBox emulator, 2 base stations, 10 daemons), each 2 × H s: plain (`--no-view`), with the
# live view (the default) and a headless Chromium watching it (when one is installed), and
# recorded (`--record`, every robot traced).
# Per game: the worst robot's motion-loop lateness p99 beside the bare 1 kHz loop of the same
# run, the sim->robot frame latency, and for the recording its size per robot-minute, what it
# missed, and a `replay --rerun all`; for the view, its stream rate and bytes a second.
#
#   deploy/record-bench.sh [R] [H]     (defaults R = 3, H = 20)
#
# As root it runs itself inside a private network namespace (nothing can leave the machine).
set -euo pipefail
cd "$(dirname "$0")/.."
R=${1:-3}
H=${2:-20}
source deploy/lib/private-netns.sh && rerun_in_private_netns "$0" "$@"
cargo build --release --quiet
bin=target/release/dynpush
out=target/record-bench
rm -rf "$out" && mkdir -p "$out"
for k in $(seq 1 "$R"); do
  echo "round $k of $R: plain, view, recorded" >&2
  "$bin" match --port 0 --json --format 5v5 --half-s "$H" --seed "$k" --no-view >"$out/plain-$k.json" 2>/dev/null || echo '{}' >"$out/plain-$k.json"
  port=$((8700 + k))
  "$bin" match --port 0 --json --format 5v5 --half-s "$H" --seed "$k" --view "127.0.0.1:$port" >"$out/view-$k.json" 2>/dev/null &
  game=$!
  browser=""
  if command -v chromium >/dev/null; then
    for _ in $(seq 1 100); do curl -sf "http://127.0.0.1:$port/frame" >/dev/null && break; sleep 0.2; done
    chromium --headless=new --no-sandbox --disable-gpu --user-data-dir="$out/profile" --window-size=1400,800 \
      "http://127.0.0.1:$port/?select=A3" >/dev/null 2>&1 &
    browser=$!
  fi
  wait "$game" || echo '{}' >"$out/view-$k.json"
  [ -n "$browser" ] && kill "$browser" 2>/dev/null && wait "$browser" 2>/dev/null || true
  "$bin" match --port 0 --json --format 5v5 --half-s "$H" --seed "$k" --no-view --record "$out/game-$k.mcap" \
    >"$out/record-$k.json" 2>/dev/null || echo '{}' >"$out/record-$k.json"
  "$bin" replay "$out/game-$k.mcap" --rerun all --json >"$out/rerun-$k.json" 2>/dev/null || true
done
echo "results kept in $out/" >&2
python3 - "$out" "$R" <<'PY'
import json, os, sys
d, rounds = sys.argv[1], int(sys.argv[2])
def load(name):
    try:
        return json.load(open(os.path.join(d, name)))
    except (OSError, ValueError):
        return {}
first = load("plain-1.json")
m = first.get("machine", {})
print(f"machine: {m.get('cpu','?')}, {m.get('cores','?')} cores")
print("| round | game | late p99 µs, worst robot | bare loop p99 µs | ratio | work p99 µs, worst | frame latency p99 ms, median robot | extra |")
print("|---|---|---|---|---|---|---|---|")
for k in range(1, rounds + 1):
    for kind in ("plain", "view", "record"):
        r = load(f"{kind}-{k}.json")
        ms = [x.get("motion") or {} for x in r.get("robots", [])]
        ms = [x for x in ms if x]
        if not ms:
            print(f"| {k} | {kind} | failed | | | | | |")
            continue
        worst = max(x["late_p99_us"] for x in ms)
        bare = r.get("bare_loop", {}).get("late_p99_us", 0.0)
        sens = sorted(x["bus"]["sensor_latency_p99_ms"] for x in r["robots"] if x.get("bus"))
        extra = ""
        if kind == "view":
            s = (r.get("view") or {}).get("stream") or {}
            extra = (f"view {s.get('frames_per_s', 0):.1f} frames/s, {s.get('bytes_per_frame', 0)/1000:.1f} kB a frame, "
                     f"{s.get('bytes_per_s', 0)/1000:.1f} kB/s to {(r.get('view') or {}).get('clients', 0)} page(s)")
        if kind == "record":
            rec = r.get("recording") or {}
            span_min = (rec.get("end_ns", 0) - rec.get("start_ns", 0)) / 60e9
            n_robots = len(r.get("robots", []))
            missed = sum((rec.get("missed") or {}).values())
            total = rec.get("messages", 0) + missed
            rerun = load(f"rerun-{k}.json")
            same = sum(1 for x in rerun.get("file_robots", []) if x["result"].get("verdict") == "identical")
            extra = (f"{rec.get('bytes', 0)/1e6:.1f} MB, {rec.get('bytes', 0)/1e6/max(span_min*n_robots, 1e-9):.1f} MB per "
                     f"robot-minute, missed {missed} of {total} ({100*missed/max(total,1):.1f} %), rerun identical {same}/{n_robots}")
        print(f"| {k} | {kind} | {worst:.0f} | {bare:.0f} | {worst/max(bare,1e-9):.2f} | "
              f"{max(x['work_p99_us'] for x in ms):.0f} | {sens[len(sens)//2]:.1f} | {extra} |")
PY
