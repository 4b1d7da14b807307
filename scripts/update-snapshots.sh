#!/usr/bin/env bash
# Regenerates the snapshot goldens in tests/snapshots/ from the current build, then shows what
# changed. Do this only when a change to the drawing (or to the physics behind a trajectory
# snapshot) is intended, and look at every changed image before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
cmake --build "$BUILD" -j2 --target pushbench_frames_tests
PUSHBENCH_UPDATE_SNAPSHOTS=1 "$BUILD/tests/pushbench_frames_tests" --gtest_filter='*Snapshot*'
git status --short tests/snapshots/
