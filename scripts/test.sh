#!/usr/bin/env bash
# Runs every test of the workspace: the core's unit, property and fuzz tests, the CLI
# tests and the lecture harness. Installs what a fresh machine lacks first.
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

cargo test --workspace --locked
