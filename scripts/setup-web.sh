#!/usr/bin/env bash
# Installs what the web build (trunk) and the browser tests (playwright-core + Chromium) need.
# Idempotent: every tool already installed at the pinned version is skipped.
# Nothing here downloads prebuilt binaries: tools are built from source (cargo install), or come
# from npm and apt.
set -euo pipefail
cd "$(dirname "$0")/.."

# Must equal the `wasm-bindgen = "=…"` pin in crates/rbkin-web/Cargo.toml and Trunk.toml.
WASM_BINDGEN_VERSION=0.2.129
TRUNK_VERSION=0.21.14

log() { printf '[setup-web] %s\n' "$*"; }

if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  log "wasm32-unknown-unknown: present"
else
  log "adding wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

# The wasm bundles build with the pinned nightly of www/rust-toolchain.toml (build-std, for
# size); rustup fetches it from the Rust distribution server like any stable target (~15 s).
WASM_TOOLCHAIN=$(sed -n 's/^channel = "\(.*\)"$/\1/p' www/rust-toolchain.toml)
wasm_sysroot=$(rustup run "$WASM_TOOLCHAIN" rustc --print sysroot 2>/dev/null || true)
if [ -n "$wasm_sysroot" ] && [ -d "$wasm_sysroot/lib/rustlib/wasm32-unknown-unknown/lib" ] \
  && [ -d "$wasm_sysroot/lib/rustlib/src/rust/library" ]; then
  log "$WASM_TOOLCHAIN (wasm32, rust-src): present"
else
  log "installing $WASM_TOOLCHAIN with rust-src and wasm32-unknown-unknown (for the wasm bundles)"
  rustup toolchain install "$WASM_TOOLCHAIN" --profile minimal -c rust-src -t wasm32-unknown-unknown
fi

# trunk builds offline (Trunk.toml): fetch every crate its cargo will need first.
./scripts/fetch-web.sh

if [ "$(wasm-bindgen --version 2>/dev/null || true)" = "wasm-bindgen $WASM_BINDGEN_VERSION" ]; then
  log "wasm-bindgen-cli $WASM_BINDGEN_VERSION: present"
else
  log "building wasm-bindgen-cli $WASM_BINDGEN_VERSION (~2 min)"
  cargo install --locked wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION"
fi

if [ "$(trunk --version 2>/dev/null || true)" = "trunk $TRUNK_VERSION" ]; then
  log "trunk $TRUNK_VERSION: present"
else
  log "building trunk $TRUNK_VERSION (~7 min)"
  cargo install --locked trunk --version "$TRUNK_VERSION"
fi

if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then
  log "chromium: present"
else
  log "installing chromium and chromium-driver (apt)"
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y chromium chromium-driver
fi

# playwright-core (driving /usr/bin/chromium), binaryen@132 (wasm-opt for trunk --release) and
# terser (trunk's post-build hook, scripts/minify-web.mjs).
if [ -x tests/browser/node_modules/.bin/wasm-opt ] && [ -d tests/browser/node_modules/playwright-core ] \
  && [ -d tests/browser/node_modules/terser ]; then
  log "npm packages in tests/browser: present"
else
  log "npm ci in tests/browser"
  (cd tests/browser && npm ci --no-audit --no-fund)
fi

log "done. Put tests/browser/node_modules/.bin on PATH for trunk's wasm-opt:"
log "  export PATH=\"\$PWD/tests/browser/node_modules/.bin:\${CARGO_HOME:-\$HOME/.cargo}/bin:\$PATH\""
