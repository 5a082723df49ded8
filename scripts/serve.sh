#!/usr/bin/env bash
# Builds the textbook (the wasm widget bundles with trunk, the vendored KaTeX and uPlot) and
# serves it locally; prints the URL. Installs what a fresh machine lacks first
# (scripts/setup-web.sh: wasm32 target, trunk, wasm-bindgen-cli, wasm-opt, Chromium, npm).
#   ./scripts/serve.sh [PORT]        (default 8080)
set -euo pipefail
cd "$(dirname "$0")/.."
command -v cargo >/dev/null 2>&1 || { [ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"; }
./scripts/setup-web.sh
export PATH="$PWD/tests/browser/node_modules/.bin:${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
./scripts/build-web.sh
exec node scripts/serve-site.mjs --dir www/dist --port "${1:-${PORT:-8080}}"
