#!/usr/bin/env bash
# Runs every test and check: the house rules (cargo fmt --check, clippy with -D warnings on
# the native and both wasm builds, the JS type check), native tests (the core's unit,
# property and fuzz tests, also with the browser's feature set --no-default-features; the CLI
# tests; the lecture harness for Chapters 8–10; the widget crate's live mechanism, options
# and tessellation), wasm (the bindings in headless Chromium with wasm-bindgen-test) and
# the lab builder's model (node --test tests/builder, no browser) and browser (Playwright
# over the built site on node:test: the widget, the chapter pages, the
# 17 worked examples, the kinetics visuals, a foreign page embedding widgets). Installs what
# a fresh machine lacks first (rustfmt and clippy here, the rest in scripts/setup-web.sh).
#   ./scripts/test.sh            everything
#   RBKIN_NATIVE_ONLY=1 ./scripts/test.sh   the native checks and cargo tests only
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v cargo >/dev/null 2>&1; then
  if [ -x "$HOME/.cargo/bin/cargo" ]; then
    export PATH="$HOME/.cargo/bin:$PATH"
  else
    echo "scripts/test.sh: cargo is missing; install Rust with rustup first" >&2
    exit 1
  fi
fi
step() { printf '\n==== [%s] %s\n' "$(date +%T)" "$*"; }

step "house: cargo fmt --check, clippy -D warnings (rustfmt.toml; the workspace lints)"
for c in rustfmt clippy; do
  rustup component list --installed 2>/dev/null | grep -q "^$c" || rustup component add "$c"
done
cargo fmt --all --check
cargo clippy --workspace --all-targets --locked -- -D warnings

step "native: cargo test --workspace"
cargo test --workspace --locked

step "native: the core with the browser's feature set (--no-default-features)"
cargo test --locked -p rbkin-core --no-default-features
[ "${RBKIN_NATIVE_ONLY:-}" = 1 ] && exit 0

step "set-up: wasm32 target, trunk, wasm-bindgen-cli, wasm-opt, Chromium, npm packages"
./scripts/setup-web.sh
export PATH="$PWD/tests/browser/node_modules/.bin:${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

step "house: clippy -D warnings on the widget's wasm builds; the JS type check (tsc --checkJs)"
cargo clippy --locked -p rbkin-web --target wasm32-unknown-unknown --features webgl --all-targets -- -D warnings
cargo clippy --locked -p rbkin-web --target wasm32-unknown-unknown --features webgpu --lib -- -D warnings
cargo clippy --locked -p rbkin-web-analyses -p rbkin-js --target wasm32-unknown-unknown --all-targets -- -D warnings
./scripts/check-js.sh

step "guard: the offline web build resolves from a fresh, empty registry cache (scripts/check-offline-web.sh)"
./scripts/check-offline-web.sh

step "build: the site (trunk build --release) and the CLI the browser tests compare with"
./scripts/build-web.sh
cargo build --release --locked -p rbkin-cli

step "builder: the model of the lab's mechanism builder under node, its scenes through the release CLI (tests/builder)"
RBKIN_CLI="$PWD/target/release/rbkin" node --test --test-reporter=spec tests/builder/

step "wasm: the bindings in headless Chromium (wasm-bindgen-test)"
CHROMEDRIVER=/usr/bin/chromedriver WASM_BINDGEN_TEST_TIMEOUT=120 \
  cargo test --locked -p rbkin-web --target wasm32-unknown-unknown --features webgl
CHROMEDRIVER=/usr/bin/chromedriver WASM_BINDGEN_TEST_TIMEOUT=120 \
  cargo test --locked -p rbkin-web-analyses --target wasm32-unknown-unknown

step "browser: node:test + Playwright (playwright-core + /usr/bin/chromium) over www/dist (scripts/browser-tests.sh)"
./scripts/browser-tests.sh

step "all tests passed"
