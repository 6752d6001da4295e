# Sourced by the benchmark scripts before they start anything: as root, the calling script
# runs again inside a private network namespace with only its loopback up, so nothing a bench
# starts can reach another machine (as a user, where unshare needs root, it runs as it is).
#
#   source "$(dirname "$0")/lib/private-netns.sh"; rerun_in_private_netns "$0" "$@"
rerun_in_private_netns() {
  if [ "$(id -u)" = 0 ] && [ -z "${DYNPUSH_BENCH_NETNS:-}" ]; then
    exec env DYNPUSH_BENCH_NETNS=1 unshare -n -- bash -c 'ip link set lo up && exec "$0" "$@"' "$@"
  fi
}
