#!/usr/bin/env bash
# Type-checks the page modules (www/js/*.js, JSDoc types, www/tsconfig.json) with the
# TypeScript compiler from tests/browser/node_modules (a devDependency there); emits nothing.
# Runs `npm ci` in tests/browser first where node_modules is missing. Exits non-zero on any
# type error.
#   ./scripts/check-js.sh
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -x tests/browser/node_modules/.bin/tsc ]; then
  (cd tests/browser && npm ci --no-audit --no-fund)
fi
# kinetics.js imports the vendored uPlot, whose declarations vendor-web.sh puts beside it.
[ -f www/vendor/uplot/uPlot.esm.d.ts ] || ./scripts/vendor-web.sh
tests/browser/node_modules/.bin/tsc -p www/tsconfig.json
echo "[check-js] www/js: no type errors"
