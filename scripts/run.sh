#!/usr/bin/env bash
# The main job: set up, build, validate the assets and run pushes of every paper object.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
pb=./build/app/pushbench
$pb check assets/objects/*.json assets/scenes/*.json
for o in irregular irregular-corner L-shape wire-cutter scissors snake-shape; do
  echo "== push: $o (robot 30 cm behind, spin 10 deg, forward 25 cm)"
  $pb push --object "$o" --spin 10 --forward 0.25 --seed 1
done
