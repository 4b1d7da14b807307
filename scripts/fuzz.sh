#!/usr/bin/env bash
# Fuzzes the command socket's router and JSON command decoding with libFuzzer (clang, ASan +
# UBSan): RUNS inputs (default one million), starting from the committed corpus. New inputs that
# found new coverage land in build-fuzz/corpus/router; copy the interesting ones into
# tests/fuzz/corpus/router (CI replays that directory). A crash leaves crash-* here and exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-1000000}
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DPUSHBENCH_FUZZ=ON -DPUSHBENCH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "${JOBS:-2}" --target pushbench_fuzz_router
mkdir -p build-fuzz/corpus/router
start=$(date +%s)
./build-fuzz/tests/fuzz/pushbench_fuzz_router -runs="$RUNS" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 build-fuzz/corpus/router tests/fuzz/corpus/router 2>&1 | tail -20
echo "fuzz: $RUNS inputs in $(( $(date +%s) - start )) s, no failure"
