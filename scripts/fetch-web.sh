#!/usr/bin/env bash
# Fetches into cargo's registry cache ($CARGO_HOME) every crate the offline web build needs:
# the two bundles' dependencies for wasm32, and std's own dependencies (dlmalloc, wasip1,
# compiler_builtins, …), which build-std compiles from rust-src and which no other build
# ever fetches. Cheap when they are cached already. Needs the pinned nightly with rust-src
# (scripts/setup-web.sh installs it first).
set -euo pipefail
cd "$(dirname "$0")/.."
WASM_TOOLCHAIN=$(sed -n 's/^channel = "\(.*\)"$/\1/p' www/rust-toolchain.toml)
sysroot=$(rustup run "$WASM_TOOLCHAIN" rustc --print sysroot)
echo "[fetch-web] std's dependencies (build-std, $WASM_TOOLCHAIN) and the bundles' crates"
rustup run "$WASM_TOOLCHAIN" cargo fetch --quiet --manifest-path "$sysroot/lib/rustlib/src/rust/library/Cargo.toml"
# For both targets: build scripts and proc-macros of the bundles' crates run on the host.
host=$(rustup run "$WASM_TOOLCHAIN" rustc -vV | sed -n 's/^host: //p')
rustup run "$WASM_TOOLCHAIN" cargo fetch --quiet --locked --target wasm32-unknown-unknown --target "$host"
