#!/usr/bin/env bash
# Runs every test: native (the core's unit, property and fuzz tests, the CLI tests, the
# lecture harness for Chapters 8–10, the web crate's tessellation tests), wasm (the bindings
# in headless Chromium with wasm-bindgen-test) and browser (Playwright over the built site:
# the widget, the chapter pages, the 17 worked examples, the kinetics visuals, a foreign page
# embedding widgets). Installs what a fresh machine lacks first (scripts/setup-web.sh).
#   ./scripts/test.sh            everything
#   RBKIN_NATIVE_ONLY=1 ./scripts/test.sh   the cargo tests only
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
if [ ! -f ../shared/lecture/examples.json ]; then
  echo "scripts/test.sh: ../shared/lecture/examples.json is missing (the lecture harness reads it)" >&2
  exit 1
fi
step() { printf '\n==== %s\n' "$*"; }

step "native: cargo test --workspace"
cargo test --workspace --locked
[ "${RBKIN_NATIVE_ONLY:-}" = 1 ] && exit 0

step "set-up: wasm32 target, trunk, wasm-bindgen-cli, wasm-opt, Chromium, npm packages"
./scripts/setup-web.sh
export PATH="$PWD/tests/browser/node_modules/.bin:$HOME/.cargo/bin:$PATH"

step "build: the site (trunk build --release) and the CLI the browser tests compare with"
./scripts/build-web.sh
cargo build --release --locked -p rbkin-cli

step "wasm: the bindings in headless Chromium (wasm-bindgen-test)"
CHROMEDRIVER=/usr/bin/chromedriver WASM_BINDGEN_TEST_TIMEOUT=120 \
  cargo test --locked -p rbkin-web --target wasm32-unknown-unknown --features webgl

step "browser: Playwright (playwright-core + /usr/bin/chromium) over www/dist"
failed=()
for t in widget answers examples pages kinetics; do
  f="tests/browser/$t.mjs"
  [ -f "$f" ] || { echo "missing $f" >&2; failed+=("$f"); continue; }
  step "browser: $f"
  node "$f" || failed+=("$f")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "browser tests failed: ${failed[*]}" >&2
  exit 1
fi
step "all tests passed"
