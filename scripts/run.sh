#!/usr/bin/env bash
# The main job: set up, build, validate the assets, then start the operator's workbench,
# `pushbench serve`, on the L-shape (collecting its strategy first, at full speed, when there is
# no valid one), and print the URL to open. It runs until Ctrl-C, which stops the robot first.
#   bash scripts/run.sh           the workbench (extra arguments go to `pushbench serve`)
#   bash scripts/run.sh demo      the batch demo: figures, a video and a summary in out/
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
pb=./build/app/pushbench
$pb check assets/objects/*.json assets/scenes/*.json >/dev/null
if [ "${1:-}" = "demo" ]; then
  shift
  exec $pb demo --out out "$@"
fi
exec $pb serve --object L-shape --collect-first 400 "$@"
