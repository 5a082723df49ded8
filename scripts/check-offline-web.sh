#!/usr/bin/env bash
# Guard: proves that scripts/fetch-web.sh alone fills a registry cache from which the web
# build resolves offline, so no step of `trunk build` depends on what earlier builds left in
# ~/.cargo. It runs the fetch under an empty temporary CARGO_HOME (the installed tools stay
# on PATH), then asks the bundles' cargo, offline and with build-std as trunk runs it, for
# its full unit graph (every crate of the three bundles and of std), which fails on any crate
# the fetch missed — without compiling anything (a few seconds).
set -euo pipefail
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
export CARGO_HOME="$tmp/cargo-home" CARGO_TARGET_DIR="$tmp/target"
./scripts/fetch-web.sh
for bundle in webgpu webgl analyses; do
  (cd www && cargo build --offline --locked --profile wasm-release --target wasm32-unknown-unknown \
     --manifest-path "../crates/rbkin-web-$bundle/Cargo.toml" -Z unstable-options --unit-graph) >"$tmp/units.json" \
    || { echo "[check-offline-web] the offline build of rbkin-web-$bundle needs crates that scripts/fetch-web.sh did not fetch" >&2; exit 1; }
  units=$(grep -o '"pkg_id"' "$tmp/units.json" | wc -l)
  echo "[check-offline-web] rbkin-web-$bundle: $units units resolve offline from a fresh registry cache"
done
