#!/usr/bin/env bash
# The normal build and the test build must resolve every dependency with the same features
# (Cargo.toml's feature pins), or `cargo test --release` compiles zenoh's tree a second time.
# Compares cargo's unit graphs of both (nothing is compiled).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
RUSTC_BOOTSTRAP=1 cargo build --release -Z unstable-options --unit-graph >"$dir/build.json"
RUSTC_BOOTSTRAP=1 cargo test --release --workspace --no-run -Z unstable-options --unit-graph >"$dir/test.json"
python3 - "$dir/build.json" "$dir/test.json" <<'PY'
import json, sys
def features(path):
    d = {}
    for u in json.load(open(path))["units"]:
        name = u["pkg_id"]
        if u["mode"] != "build" or name.split("#")[-1].startswith("dynpush"):
            continue
        d.setdefault(name, set()).update(u["features"])
    return d
build, test = features(sys.argv[1]), features(sys.argv[2])
differ = {k: sorted(test[k] ^ build[k]) for k in build if k in test and build[k] != test[k]}
for k, f in sorted(differ.items()):
    print(f"features differ between the release build and the test build: {k.split('#')[-1]} {f}")
if differ:
    print("pin them in Cargo.toml's [dependencies] (see the feature pins there)")
    sys.exit(1)
print(f"one feature set for the release and the test build ({len(build)} packages)")
PY
