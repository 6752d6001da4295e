#!/usr/bin/env bash
# Flood benchmark (issue 11, bad input): a refereed 2-robot match on the team's multicast group,
# once quiet and once while a flooder sends 10 000 datagrams/s to the team port (garbage,
# truncated frames, wrong versions, implausible shares), for the match's whole duration. Prints
# each robot's motion-loop lateness beside the bare 1 kHz loop of the same run, and what the
# robots rejected. Bounded: the flood stops with the match, the match by its duration.
#
#   deploy/flood-bench.sh [SECONDS]     (default 12)
#
# As root it runs inside a private network namespace (multicast on its `lo` only); otherwise on
# 127.0.0.1 with TTL 1.
set -euo pipefail
cd "$(dirname "$0")/.."
S=${1:-12}
source deploy/lib/private-netns.sh && rerun_in_private_netns "$0" "$@"
cargo build --release --quiet
bin=target/release/dynpush
out=target/flood-bench
rm -rf "$out" && mkdir -p "$out"
PORT=7460
run() {
  "$bin" match --port 0 --json --full --duration "$S" --team-port "$PORT" >"$out/$1.json" 2>/dev/null || echo '{}' >"$out/$1.json"
}
run quiet
python3 - "$PORT" "$((S + 10))" <<'PY' &
import os, socket, struct, sys, time
port, seconds = int(sys.argv[1]), float(sys.argv[2])
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF, socket.inet_aton("127.0.0.1"))
s.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
junk = [os.urandom(180), b"\x01\x00" + os.urandom(178), struct.pack("<H", 7) + os.urandom(100), b"\x01", os.urandom(1400)]
end, sent, rate = time.time() + seconds, 0, 10_000
t0 = time.time()
while time.time() < end:
    for _ in range(100):
        s.sendto(junk[sent % len(junk)], ("224.16.32.127", port))
        sent += 1
    # Pace to `rate` datagrams per second.
    ahead = sent / rate - (time.time() - t0)
    if ahead > 0:
        time.sleep(ahead)
print(f"flooder: {sent} datagrams in {time.time() - t0:.1f} s", file=sys.stderr)
PY
flood=$!
sleep 0.5
run flood
kill "$flood" 2>/dev/null || true
wait "$flood" 2>/dev/null || true
python3 - "$out" <<'PY'
import json, os, sys
d = sys.argv[1]
for name in ("quiet", "flood"):
    r = json.load(open(os.path.join(d, name + ".json")))
    b = r.get("bare_loop", {})
    print(f"{name}: goals {r.get('goals')}, bare loop p99 {b.get('late_p99_us', 0):.0f} µs")
    for x in r.get("robots", []):
        m, bus = x.get("motion") or {}, x.get("bus") or {}
        ratio = m.get("late_p99_us", 0) / max(b.get("late_p99_us", 1), 1)
        print(f"  {x['name']}: motion {m.get('hz', 0):.1f} Hz, late p99 {m.get('late_p99_us', 0):.0f} µs "
              f"({ratio:.2f}× bare), max {m.get('late_max_us', 0):.0f} µs, skipped {m.get('skipped')}; "
              f"datagrams in {bus.get('channel', {}).get('datagrams_in')}, rejected {bus.get('rejected')}, "
              f"received {bus.get('received')}")
PY
