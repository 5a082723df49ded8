#!/usr/bin/env bash
# Builds the static site into www/dist: the two widget bundles (WebGPU, WebGL2) with
# `trunk build --release`, the pages, the scenes and the vendored libraries. Expects the
# tools of scripts/setup-web.sh on PATH.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$PWD/tests/browser/node_modules/.bin:${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"
./scripts/vendor-web.sh
(cd www && trunk build --release)
echo "[build-web] www/dist: $(du -sh www/dist | cut -f1)"
