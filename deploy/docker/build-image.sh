#!/usr/bin/env bash
# Builds the `dynpush:local` image FROM scratch out of this checkout's release binary: the
# binary, every shared library `ldd` names (at the same paths, the dynamic loader among them),
# the scenarios under /scenarios and the compose network's team table. Nothing is pulled.
set -euo pipefail
cd "$(dirname "$0")/../.."
# DYNPUSH_BIN: an already built binary (the tests pass their own); otherwise build one.
bin=${DYNPUSH_BIN:-}
if [ -z "$bin" ]; then
  cargo build --release --quiet
  bin=target/release/dynpush
fi
ctx=target/docker
rm -rf "$ctx" && mkdir -p "$ctx/rootfs/usr/local/bin" "$ctx/rootfs/scenarios" "$ctx/rootfs/etc" "$ctx/rootfs/tmp"
chmod 1777 "$ctx/rootfs/tmp"
cp "$bin" "$ctx/rootfs/usr/local/bin/dynpush"
for lib in $(ldd "$bin" | grep -o '/[^ ]*'); do
  mkdir -p "$ctx/rootfs$(dirname "$lib")"
  cp -L "$lib" "$ctx/rootfs$lib"
done
cp deploy/scenarios/*.toml "$ctx/rootfs/scenarios/"
# Each compose file has its own subnet (tests run them one after another, and an engine may keep a
# network a moment after `down`), so each has its own team table of base-station addresses.
cp deploy/docker/teams.json "$ctx/rootfs/etc/dynpush-teams.json"
cp deploy/docker/teams-5v5.json "$ctx/rootfs/etc/dynpush-teams-5v5.json"
cp deploy/docker/zenoh-multicast.json5 "$ctx/rootfs/etc/dynpush-zenoh-multicast.json5"
cp deploy/docker/Dockerfile "$ctx/"
docker build --quiet --tag dynpush:local "$ctx"
