#!/usr/bin/env bash
# A whole match and then some (issue 32): one 5v5 game of 2 × M/2 minutes as processes (sim,
# RefBox emulator, 2 base stations, 10 robot daemons, the live view with a client watching its
# stream; with --record, the recorder too), every child's memory and open files sampled each
# minute. Prints, with the machine: each process's growth after the first 2 minutes, every
# motion loop's rate, overruns and p99 lateness beside the bare 1 kHz loop of the same run,
# shares lost on loopback, and the score against the referee's GOAL commands.
#
#   deploy/soak.sh [M] [--record]     (default M = 30 minutes)
#
# As root it runs itself inside a private network namespace (nothing can leave the machine).
set -euo pipefail
cd "$(dirname "$0")/.."
M=${1:-30}
RECORD=${2:-}
source deploy/lib/private-netns.sh && rerun_in_private_netns "$0" "$@"
cargo build --release --quiet
bin=target/release/dynpush
out=target/soak
rm -rf "$out" && mkdir -p "$out"
half_s=$(python3 -c "print($M * 30)")
extra=()
[ "$RECORD" = "--record" ] && extra+=(--record "$out/soak.mcap")
port=8790
echo "soak: a 5v5 game of 2 × $half_s s, view on 127.0.0.1:$port ${RECORD}" >&2
"$bin" match --port 0 --json --format 5v5 --half-s "$half_s" --sample-s 60 \
  --view "127.0.0.1:$port" "${extra[@]}" >"$out/summary.json" 2>"$out/match.log" &
game=$!
# A client of the live view's stream for the whole game: the WebSocket handshake, then every
# frame read and dropped (what a browser tab left open does to the view's process).
python3 - "$port" >"$out/viewer.log" 2>&1 <<'PY' &
import base64, os, socket, sys, time
port = int(sys.argv[1])
for _ in range(300):
    try:
        s = socket.create_connection(("127.0.0.1", port), timeout=1)
        break
    except OSError:
        time.sleep(0.2)
else:
    sys.exit("the view never answered")
key = base64.b64encode(os.urandom(16)).decode()
s.sendall((f"GET /ws HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
s.settimeout(None)
got = 0
while True:
    b = s.recv(65536)
    if not b:
        break
    got += len(b)
print(f"viewer: {got} bytes of the view's stream")
PY
viewer=$!
wait "$game" || echo "the match exited with an error (see $out/match.log)" >&2
kill "$viewer" 2>/dev/null || true
wait "$viewer" 2>/dev/null || true
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
python3 - "$out/summary.json" "$out/viewer.log" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
m = s.get("machine", {})
print(f"machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores")
print(f"a 5v5 game of 2 × {s.get('half_s')} s: {s['wall_time_s']/60:.1f} min wall, score {s.get('score')}, "
      f"referee phase {s['referee'].get('phase')}")
cmds = s["referee"].get("commands", [])
goals = [sum(1 for c in cmds if c.split()[:2] == ["GOAL", t]) for t in "AB"]
print(f"score against the referee's GOAL commands: {s.get('score')} vs {goals}")
print("| process | samples | RSS first → last (MiB) | growth after 2 min | files | file growth |")
print("|---|---|---|---|---|---|")
for c in s.get("resources", []):
    sm = c["samples"]
    g = c.get("rss_growth")
    print(f"| {c['name']} | {len(sm)} | {sm[0]['rss_kib']/1024:.1f} → {sm[-1]['rss_kib']/1024:.1f} | "
          f"{'—' if g is None else f'{100*g:+.1f} %'} | {sm[0]['fds']} → {sm[-1]['fds']} | {c.get('fd_growth')} |")
bare = s["bare_loop"]["late_p99_us"]
print(f"bare 1 kHz loop in the same run: late p99 {bare:.0f} µs")
# Where the CPU went (the kernel's schedstat, at the last sample): how busy the cores were and
# how long each motion loop waited for a core at a wake-up.
threads = [t for c in s.get("resources", []) for t in c.get("threads", [])]
motion = [t for t in threads if t["group"] == "motion"]
if motion:
    core_s = s["wall_time_s"] * m.get("cores", 1)
    slices = max(sum(t["slices"] for t in motion), 1)
    print(f"cores {100 * sum(t['cpu_s'] for t in threads) / core_s:.0f} % busy; motion loops "
          f"{1e6 * sum(t['cpu_s'] for t in motion) / slices:.1f} µs on a core and "
          f"{1e6 * sum(t['run_wait_s'] for t in motion) / slices:.0f} µs waiting for one per wake-up")
print("| robot | Hz | ticks | overruns | skipped | late p99 (µs) | × bare | shares lost | rejected |")
print("|---|---|---|---|---|---|---|---|---|")
for r in s.get("robots", []):
    mo, bus = r["motion"], r["bus"]
    print(f"| {r['name']} | {mo['hz']:.1f} | {mo['ticks']} | {mo['overruns']} | {mo.get('skipped', 0)} | "
          f"{mo['late_p99_us']:.0f} | {mo['late_p99_us']/max(bare,1):.2f} | {bus['lost']} | {bus['rejected']} |")
print(open(sys.argv[2]).read().strip())
PY
echo "kept in $out/" >&2
