#!/usr/bin/env bash
# The browser tests (tests/browser/*.mjs, node:test + playwright-core driving /usr/bin/chromium)
# over the built site, in order: widget analyses answers examples pages kinetics exercises
# builder. One `node --test` per file (a single `node --test a b c` sorts its files by name),
# each printing node's summary;
# a failing file does not stop the others, and the script fails if any did.
# Needs tests/browser/node_modules (npm ci there), www/dist (./scripts/build-web.sh) and the
# release CLI (cargo build --release -p rbkin-cli); RBKIN_DIST, RBKIN_BIN and RBKIN_CLI point
# elsewhere. Extra arguments go to node (e.g. --test-name-pattern='Example 8\.3').
#   ./scripts/browser-tests.sh
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -d tests/browser/node_modules/playwright-core ]; then
  echo "scripts/browser-tests.sh: tests/browser/node_modules is missing (cd tests/browser && npm ci)" >&2
  exit 1
fi
failed=()
for t in widget analyses answers examples pages kinetics exercises builder; do
  f="tests/browser/$t.mjs"
  printf '\n==== browser: %s\n' "$f"
  node --test --test-concurrency=1 --test-reporter=spec "$@" "$f" || failed+=("$f")
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "browser tests failed: ${failed[*]}" >&2
  exit 1
fi
echo "browser tests: all passed"
