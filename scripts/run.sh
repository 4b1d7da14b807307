#!/usr/bin/env bash
# The main job: set up, build, validate the assets, then `pushbench demo`: learn (or reuse) a
# strategy for the L-shape, deliver it to three goals with ours and the dipole field, and write
# the strategy figure, a trajectories figure, a video and a summary into out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
pb=./build/app/pushbench
$pb check assets/objects/*.json assets/scenes/*.json
$pb demo --out out "$@"
