#!/usr/bin/env bash
# Runs a command in a network namespace of its own: loopback up, with a second, private address
# on it (10.254.0.1/32) that leads nowhere. Cluster engines (Slurm, Ray) started inside reach only
# each other; the second address is there because resolvers asked for "an address of this host"
# (getaddrinfo with AI_ADDRCONFIG) find none on a host with 127.0.0.1 alone.
#
#   deploy/sandbox.sh CMD [ARGS...]
#
# Needs root or user namespaces (unshare), and ip (iproute2).
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: sandbox.sh CMD [ARGS...]" >&2; exit 2; }
exec unshare -n -- bash -c '
  set -e
  ip link set lo up
  ip addr add 10.254.0.1/32 dev lo
  exec "$@"' sandbox "$@"
