#!/usr/bin/env bash
# Copies the textbook's third-party libraries from npm (www/package.json) into www/vendor/
# (ignored by git; trunk copies it into the site). KaTeX and uPlot are served from the site
# itself: no page loads anything from a CDN.
set -euo pipefail
cd "$(dirname "$0")/../www"
if [ ! -d node_modules/katex ] || [ ! -d node_modules/uplot ]; then
  npm ci --no-audit --no-fund
fi
rm -rf vendor
mkdir -p vendor/katex vendor/uplot
cp node_modules/katex/dist/katex.min.js node_modules/katex/dist/katex.min.css vendor/katex/
cp -r node_modules/katex/dist/fonts vendor/katex/
cp node_modules/katex/LICENSE vendor/katex/LICENSE
cp node_modules/uplot/dist/uPlot.iife.min.js node_modules/uplot/dist/uPlot.esm.js node_modules/uplot/dist/uPlot.min.css vendor/uplot/
# uPlot's own type declarations, beside the module the pages import (scripts/check-js.sh).
cp node_modules/uplot/dist/uPlot.d.ts vendor/uplot/uPlot.esm.d.ts
cp node_modules/uplot/LICENSE vendor/uplot/LICENSE
echo "[vendor-web] www/vendor: katex $(node -p 'require("./node_modules/katex/package.json").version'), uplot $(node -p 'require("./node_modules/uplot/package.json").version')"
