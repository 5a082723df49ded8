#!/usr/bin/env bash
# Regenerates www/kinetics-fixtures/*.json from the rbkin CLI: the reports and time series
# the kinetics demo page (www/kinetics-demo.html) shows when js/rbkin.js is not available
# (?source=fixtures). Usage: scripts/kinetics-fixtures.sh  (builds the CLI if needed)
set -euo pipefail
cd "$(dirname "$0")/.."
R=target/release/rbkin
[ -x "$R" ] || cargo build --release -p rbkin-cli
S=www/scenes/lecture
O=www/kinetics-fixtures
mkdir -p "$O"
for ex in ex9-1 ex9-2 ex9-3 ex9-4 ex9-5 ex9-6 ex10-1 ex10-2 ex10-3 ex10-4 ex10-6; do
  "$R" analyze "$S/$ex.json" --json > "$O/$ex.analyze.json"
done
for f in www/scenes/concepts/c9-*.json www/scenes/concepts/c10-*.json; do
  "$R" analyze "$f" --json > "$O/$(basename "$f" .json).analyze.json"
done
# a test scene with every kind of load (drivers, springs, dampers, torsion, a body-fixed scaled force; cm, deg)
"$R" analyze "$O/driven-bar.scene.json" --t 0.7 --json > "$O/driven-bar.analyze.json"
"$R" simulate "$S/ex10-1.json" --json --every 0.02 > "$O/ex10-1.simulate.json"
"$R" simulate "$S/ex10-6.json" --json --every 0.02 > "$O/ex10-6.simulate.json"
echo "[kinetics-fixtures] $(ls "$O" | wc -l) files in $O"
