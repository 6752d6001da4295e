#!/usr/bin/env bash
# Hostile traffic during a whole refereed 5v5 game (issue 32). Both teams keyed (the match's
# default); for the whole game an attacker on the same network, at RATE datagrams a second on
# the two teams' group and ports:
#   - another team's robots: each team's genuine sealed shares, caught off the air, sent to the
#     other team's port (sealed with a key that is not theirs),
#   - spoofed teammates: a caught share with its seal stripped (a plain frame with a
#     teammate's id and a fresh sequence number), and one with its tag altered,
#   - replays: a caught share sent again at once from another socket, and again seconds later,
#   - garbage: random bytes, and the seal's magic followed by random bytes;
# and on zenoh, a referee impersonator: each team's relayed referee commands caught and sent
# again, sent without their seal and with a forged tag, and junk on the referee key.
# Prints, with the machine and the commit: what the attacker sent by kind, what each robot
# refused by kind, the shares each robot took against what its teammates sent, the motion
# loops beside the bare 1 kHz loop of the same run, the referee state every robot ended in,
# and the score against the referee's GOAL commands.
#
#   deploy/hostile-bench.sh [HALF_S] [RATE] [--zenoh-acl]   (default 2 × 60 s, 10000 datagrams/s)
#
# With --zenoh-acl the match runs through a zenoh router with access control, and the referee
# impersonator is an insider: it holds robot A2's own credentials (a robot taken over), so it
# gets a session, and the router must refuse every referee frame it puts.
#
# As root it runs itself inside a private network namespace (nothing can leave the machine).
# The referee impersonator needs Python's eclipse-zenoh (DYNPUSH_PYTHON names a python that has
# it; otherwise a venv in /tmp is made from PyPI); without it that part is skipped and says so.
set -euo pipefail
cd "$(dirname "$0")/.."
HALF=${1:-60}
RATE=${2:-10000}
ACL=${3:-}
case "$ACL" in ""|--zenoh-acl) ;; *) echo "usage: $0 [HALF_S] [RATE] [--zenoh-acl]" >&2; exit 2 ;; esac
# Python's zenoh from PyPI, before the namespace (where no registry can be reached).
if [ -z "${DYNPUSH_PYTHON:-}" ]; then
  venv=/tmp/dynpush-zenoh-cli
  if ! "$venv/bin/python" -c 'import zenoh' 2>/dev/null; then
    { python3 -m venv "$venv" && "$venv/bin/pip" install --quiet --disable-pip-version-check eclipse-zenoh; } >&2 || true
  fi
  if "$venv/bin/python" -c 'import zenoh' 2>/dev/null; then
    export DYNPUSH_PYTHON="$venv/bin/python"
  else
    export DYNPUSH_PYTHON=python3
  fi
fi
py=$DYNPUSH_PYTHON
source deploy/lib/private-netns.sh && rerun_in_private_netns "$0" "$@"
cargo build --release --quiet
bin=target/release/dynpush
out=target/hostile-bench
rm -rf "$out" && mkdir -p "$out"
ZPORT=7480
TPORT=7470
limit=$((2 * HALF + 150))
echo "hostile: a keyed 5v5 game of 2 × $HALF s, attacker at $RATE datagrams/s" >&2
"$bin" match --port "$ZPORT" --team-port "$TPORT" --json --format 5v5 --half-s "$HALF" --no-view \
  $ACL >"$out/summary.json" 2>"$out/match.log" &
game=$!
# Where the match writes robot A2's zenoh credentials (`match --zenoh-acl`), or nothing.
creds=""
[ -n "$ACL" ] && creds="${TMPDIR:-/tmp}/dynpush-match-$game-acl/robot-A2.json5"
"$py" - "$ZPORT" "$TPORT" "$RATE" "$limit" "$out/attacker.json" "$creds" >"$out/attacker.log" 2>&1 <<'PY' &
import json, os, random, signal, socket, struct, sys, threading, time
zport, tport, rate, limit, out = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4]), sys.argv[5]
creds = sys.argv[6]
GROUP, SEAL = "224.16.32.127", 38
rng = random.Random(32)
caught = {tport: [], tport + 1: []}  # (time, frame), newest last
sent = {}
stop = threading.Event()

def count(kind, n=1):
    sent[kind] = sent.get(kind, 0) + n

def finish(*_):
    stop.set()

signal.signal(signal.SIGTERM, finish)

def listen(port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
    s.bind((GROUP, port))
    s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                 struct.pack("4s4s", socket.inet_aton(GROUP), socket.inet_aton("127.0.0.1")))
    s.settimeout(0.2)
    mine = set()
    while not stop.is_set():
        try:
            b, src = s.recvfrom(65536)
        except socket.timeout:
            continue
        # Only the robots' sealed shares, not our own datagrams looped back.
        if src[0] == "127.0.0.1" and src[1] in own_ports:
            continue
        if len(b) > SEAL and b[:2] == b"\xa7\x5e":
            c = caught[port]
            c.append((time.time(), b))
            del c[:-400]

tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_IF, socket.inet_aton("127.0.0.1"))
tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
tx.bind(("127.0.0.1", 0))
own_ports = {tx.getsockname()[1]}
for p in caught:
    threading.Thread(target=listen, args=(p,), daemon=True).start()

def flip(b, at):
    b = bytearray(b)
    b[at] ^= 0x20
    return bytes(b)

def one(port):
    """One hostile datagram for the team on `port`: (kind, bytes)."""
    other = tport + 1 if port == tport else tport
    c, co = caught[port], caught[other]
    k = rng.randrange(8)
    if k == 0 and co:
        return "other_team", co[-1][1]
    if k == 1 and c:
        return "plain_teammate", c[-1][1][SEAL:]
    if k == 2 and c:
        return "bad_tag", flip(c[-1][1], 6 + rng.randrange(32))
    if k == 3 and c:
        return "altered_body", flip(c[-1][1], SEAL + rng.randrange(len(c[-1][1]) - SEAL))
    if k == 4 and c:
        return "replay_now", c[-1][1]
    if k == 5 and c and c[0][0] < time.time() - 3:
        old = [f for t, f in c if t < time.time() - 3]
        return "replay_old", old[rng.randrange(len(old))]
    if k == 6:
        return "seal_magic_junk", b"\xa7\x5e" + os.urandom(rng.randrange(0, 400))
    return "garbage", os.urandom(rng.randrange(1, 1400))

# The referee impersonator, on zenoh.
z = None
try:
    import zenoh
    conf = None
    if creds:
        # An insider: robot A2's own file, once the match has written it.
        for _ in range(100):
            if os.path.exists(creds):
                conf = zenoh.Config.from_file(creds)
                break
            time.sleep(0.3)
    else:
        conf = zenoh.Config.from_json5(json.dumps({
            "mode": "peer", "connect": {"endpoints": [f"tcp/127.0.0.1:{zport}"]},
            "scouting": {"multicast": {"enabled": False}, "gossip": {"enabled": True, "multihop": False}}}))
    for _ in range(100 if conf is not None else 0):
        try:
            z = zenoh.open(conf)
            break
        except Exception:
            time.sleep(0.3)
except ImportError:
    print("skipped: the referee impersonator needs Python's eclipse-zenoh", file=sys.stderr)
referee_caught = {"A": [], "B": []}
pubs = {}
if z is not None:
    def on_referee(s):
        team = str(s.key_expr).split("/")[2]
        b = bytes(s.payload.to_bytes())
        # Only the base stations' sealed frames (our own puts come back to us too).
        if team in referee_caught and len(b) > SEAL and b[:2] == b"\xa7\x5e":
            referee_caught[team].append(b)
            del referee_caught[team][:-50]
    sub = z.declare_subscriber("dynpush/team/*/referee", on_referee)
    pubs = {t: z.declare_publisher(f"dynpush/team/{t}/referee") for t in "AB"}

def impersonate():
    for t, pub in pubs.items():
        c = referee_caught[t]
        pub.put(os.urandom(rng.randrange(1, 200)))
        count("referee_garbage")
        if c:
            f = c[rng.randrange(len(c))]
            pub.put(f)
            count("referee_replay")
            pub.put(f[SEAL:])
            count("referee_plain")
            pub.put(flip(f, 6 + rng.randrange(32)))
            count("referee_bad_tag")

t0 = time.time()
n = 0
next_referee = t0
error = None
try:
  while not stop.is_set() and time.time() - t0 < limit:
      for _ in range(50):
          port = tport + (n & 1)
          kind, b = one(port)
          try:
              tx.sendto(b, (GROUP, port))
              count(kind)
          except OSError:
              count("send_error")
          n += 1
      if pubs and time.time() >= next_referee:
          next_referee += 0.25
          impersonate()
      ahead = n / rate - (time.time() - t0)
      if ahead > 0:
          time.sleep(ahead)
except Exception as e:  # what went wrong is kept with the counts, and the process still ends
    error = repr(e)
elapsed = time.time() - t0
json.dump({"seconds": elapsed, "datagrams": n, "rate": n / max(elapsed, 1e-9), "sent": sent,
           "referee_impersonator": z is not None, "insider": bool(creds), "error": error},
          open(out, "w"))
print(f"attacker: {n} datagrams in {elapsed:.1f} s" + (f", stopped by {error}" if error else ""),
      file=sys.stderr)
sys.stderr.flush()
# Zenoh's threads would keep the interpreter alive.
os._exit(0)
PY
attacker=$!
wait "$game" || echo "the match exited with an error (see $out/match.log)" >&2
kill -TERM "$attacker" 2>/dev/null || true
for _ in $(seq 50); do kill -0 "$attacker" 2>/dev/null || break; sleep 0.1; done
kill -KILL "$attacker" 2>/dev/null || true
wait "$attacker" 2>/dev/null || true
echo "commit $(git rev-parse --short HEAD 2>/dev/null || echo '?')"
python3 - "$out/summary.json" "$out/attacker.json" "$out/attacker.log" <<'PY'
import json, os, sys
s = json.load(open(sys.argv[1]))
a = json.load(open(sys.argv[2])) if os.path.exists(sys.argv[2]) else {}
m = s.get("machine", {})
print(f"machine: {m.get('cpu', '?')}, {m.get('cores', '?')} cores")
print(f"attacker: {a.get('datagrams', 0)} datagrams in {a.get('seconds', 0):.0f} s "
      f"({a.get('rate', 0):.0f}/s); by kind {json.dumps(a.get('sent', {}), sort_keys=True)}")
print(open(sys.argv[3]).read().strip())
cmds = s["referee"].get("commands", [])
goals = [sum(1 for c in cmds if c.split()[:2] == ["GOAL", t]) for t in "AB"]
print(f"game: phase {s['referee'].get('phase')}, score {s.get('score')} vs the referee's GOAL commands {goals}")
bare = s["bare_loop"]["late_p99_us"]
print(f"bare 1 kHz loop in the same run: late p99 {bare:.0f} µs")
if s.get("zenoh_router") is not None:
    r = s["zenoh_router"]
    print(f"zenoh router (access control; the impersonator held robot A2's credentials): "
          f"{r['received']} messages in, refused {json.dumps(r['denied'], sort_keys=True)}")
robots = s.get("robots", [])
sent = {r["name"]: r["bus"]["sent"] for r in robots}
print("| robot | Hz | skipped | late p99 × bare | shares taken / teammates sent | peers | referee mode | refused by kind |")
print("|---|---|---|---|---|---|---|---|")
for r in robots:
    mo, bus = r["motion"], r["bus"]
    mates = sum(n for k, n in sent.items() if k[0] == r["name"][0] and k != r["name"])
    peers = ",".join(p.get("peer", "?") for p in bus.get("peers", []))
    kinds = ", ".join(f"{k} {v}" for k, v in sorted(bus.get("rejected_by_kind", {}).items()) if v)
    print(f"| {r['name']} | {mo['hz']:.1f} | {mo.get('skipped', 0)} | {mo['late_p99_us']/max(bare,1):.2f} | "
          f"{bus['received']} / {mates} | {peers} | {r.get('referee_mode')} | {kinds} |")
PY
echo "kept in $out/" >&2
