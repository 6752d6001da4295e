#!/usr/bin/env bash
# A team network on one machine (docs/src/operations/faults.md): one network namespace per robot, each with an
# `eth0` on one bridge, and real packet faults with nftables inside a robot's namespace. The
# tests, the fault benchmark and a person at a shell all build it with this script.
#
# Run it as root inside a private network and mount namespace, so nothing can reach the
# machine's real interfaces and nothing is left behind when the shell ends:
#
#   sudo unshare --net --mount --propagation private bash
#   mount -t tmpfs none /run/netns            # (mkdir -p /run/netns first if it is missing)
#   ip link set lo up
#   deploy/netns-team.sh up dp- A1 A2         # bridge dp-br 10.77.0.254, hosts dp-A1 .1, dp-A2 .2
#   deploy/netns-team.sh drop dp- A2 30       # A2 loses 30 % of the team datagrams it receives
#   dynpush match --netns dp- --host-addr 10.77.0.254 --team-port 7450
#
# Commands:
#   up PREFIX NAME...      the bridge PREFIX'br' (10.77.0.254/24) and a namespace per NAME
#                          (PREFIX NAME, its eth0 10.77.0.k for the k-th NAME)
#   drop PREFIX NAME PCT   NAME drops PCT % of the team-group datagrams it receives
#                          (nft `numgen random`); PCT 0 removes the rule
#   cut PREFIX NAME        NAME neither sends nor receives any team-group datagram (a partition)
#   heal PREFIX NAME       NAME's fault rules removed
#   down PREFIX NAME...    namespaces and bridge deleted
#   drop-container CONTAINER PCT   the same drop inside a docker container's network namespace,
#                          entered from the host with nsenter (the compose match: e.g.
#                          `deploy/netns-team.sh drop-container dynpush-robot-a2-1 30`);
#                          cut-container and heal-container likewise
#
# The team groups are 224.16.32.0/24 (the MSL team table's); only they are touched, so the
# zenoh links to the sim and the RefBox keep working through a fault, as on a real field where
# the team's multicast and the referee's TCP are separate flows.
set -euo pipefail

GROUPS_NET=224.16.32.0/24
SUBNET=10.77.0
TABLE=dynpush_fault

usage() {
    sed -n '2,34p' "$0" >&2
    exit 2
}

ns_nft() {
    local ns=$1
    shift
    case "$ns" in
    pid:*) nsenter --target "${ns#pid:}" --net -- nft "$@" ;;
    *) ip netns exec "$ns" nft "$@" ;;
    esac
}

container_ns() {
    local pid
    pid=$(docker inspect --format '{{.State.Pid}}' "$1")
    [ "$pid" -gt 0 ] || { echo "container $1 is not running" >&2; exit 1; }
    echo "pid:$pid"
}

drop_in() {
    local ns=$1 pct=$2
    fresh_table "$ns"
    if [ "$pct" -ge 100 ]; then
        # numgen's `mod 100` gives 0..99: "< 100" is no valid rule; everything is.
        ns_nft "$ns" add rule inet "$TABLE" in ip daddr "$GROUPS_NET" counter drop
    elif [ "$pct" -gt 0 ]; then
        ns_nft "$ns" add rule inet "$TABLE" in ip daddr "$GROUPS_NET" numgen random mod 100 "<" "$pct" counter drop
    fi
}

cut_in() {
    fresh_table "$1"
    ns_nft "$1" add rule inet "$TABLE" in ip daddr "$GROUPS_NET" counter drop
    ns_nft "$1" add rule inet "$TABLE" out ip daddr "$GROUPS_NET" counter drop
}

fresh_table() {
    local ns=$1
    ns_nft "$ns" delete table inet "$TABLE" 2>/dev/null || true
    ns_nft "$ns" add table inet "$TABLE"
    ns_nft "$ns" add chain inet "$TABLE" in '{ type filter hook input priority 0; policy accept; }'
    ns_nft "$ns" add chain inet "$TABLE" out '{ type filter hook output priority 0; policy accept; }'
}

cmd=${1:-}
[ -n "$cmd" ] || usage
shift
case "$cmd" in
up)
    prefix=${1:?prefix}
    shift
    br="${prefix}br"
    ip link add "$br" type bridge
    # Flood multicast to every port: with snooping on and no querier the bridge would learn
    # no members and drop the group.
    ip link set "$br" type bridge mcast_snooping 0
    ip addr add "$SUBNET.254/24" dev "$br"
    ip link set "$br" up
    ip route add 224.0.0.0/4 dev "$br" 2>/dev/null || true
    k=0
    for name in "$@"; do
        k=$((k + 1))
        ns="$prefix$name"
        ip netns add "$ns"
        ip link add "v$prefix$k" type veth peer name eth0 netns "$ns"
        ip link set "v$prefix$k" master "$br" up
        ip -n "$ns" link set lo up
        ip -n "$ns" addr add "$SUBNET.$k/24" dev eth0
        ip -n "$ns" link set eth0 up
        ip -n "$ns" route add 224.0.0.0/4 dev eth0
    done
    ;;
drop)
    drop_in "${1:?prefix}${2:?name}" "${3:?percent}"
    ;;
cut)
    cut_in "${1:?prefix}${2:?name}"
    ;;
heal)
    ns_nft "${1:?prefix}${2:?name}" delete table inet "$TABLE" 2>/dev/null || true
    ;;
drop-container)
    drop_in "$(container_ns "${1:?container}")" "${2:?percent}"
    ;;
cut-container)
    cut_in "$(container_ns "${1:?container}")"
    ;;
heal-container)
    ns_nft "$(container_ns "${1:?container}")" delete table inet "$TABLE" 2>/dev/null || true
    ;;
down)
    prefix=${1:?prefix}
    shift
    for name in "$@"; do
        ip netns delete "$prefix$name" 2>/dev/null || true
    done
    ip link delete "${prefix}br" 2>/dev/null || true
    ;;
*)
    usage
    ;;
esac
