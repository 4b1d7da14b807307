#!/usr/bin/env bash
# The main job: set up, build, validate the assets, push every paper object once, then learn a
# strategy for the L-shape and deliver it from the six Fig. 10 starts, learned vs dipole.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
pb=./build/app/pushbench
$pb check assets/objects/*.json assets/scenes/*.json
for o in irregular irregular-corner L-shape wire-cutter scissors snake-shape; do
  echo "== push: $o (robot 30 cm behind, spin 10 deg, forward 25 cm)"
  $pb push --object "$o" --spin 10 --forward 0.25 --seed 1
done
mkdir -p out
echo "== collect: L-shape strategy (400 samples + evaluation)"
$pb collect --scene fig10 --object L-shape --samples 400 --evaluate --no-sync --out out/L-shape.csv \
  || echo "(the evaluation did not converge; delivering with the strategy as collected)"
for s in A B C D E F; do
  for m in learned dipole; do
    echo "== deliver: L-shape from $s, $m"
    $pb deliver --scene fig10 --start "$s" --object L-shape --strategy out/L-shape.csv --method "$m" || true
  done
done
