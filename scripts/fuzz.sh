#!/usr/bin/env bash
# Fuzzes pushbench's readers with libFuzzer (clang, ASan + UBSan): RUNS inputs each (default one
# million), starting from the committed corpora. Targets (default: all):
#   router          the command socket's routes and JSON command decoding
#   asset           the object and scene readers
#   strategy        the strategy CSV reader
#   tracking_files  the calibration and board readers
#   simulate        check-then-simulate: what the readers accept must simulate without a crash
#   link            the robot link's datagrams and the Create 2 sensor stream
#   secure_link     PB2: the robot's and the controller's readers of the authenticated link
#   connection      raw bytes into a whole connection of the command socket (heads, bodies,
#                   upgrades, WebSocket frames) on a loopback port
# New inputs that found new coverage land in build-fuzz/corpus/TARGET; copy the interesting
# ones into tests/fuzz/corpus/TARGET and record their outcomes (build/tests/fuzz/pushbench_fuzz_TARGET
# tests/fuzz/corpus/TARGET tests/fuzz/outcomes/TARGET.txt --record): CI replays that directory
# and fails on any input whose outcome changed. A crash leaves crash-* here
# and exits 1. Usage: RUNS=100000 scripts/fuzz.sh asset strategy
set -euo pipefail
cd "$(dirname "$0")/.."
RUNS=${RUNS:-1000000}
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(router asset strategy tracking_files simulate link secure_link connection)
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DPUSHBENCH_FUZZ=ON -DPUSHBENCH_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-fuzz -j "${JOBS:-2}" --target "${targets[@]/#/pushbench_fuzz_}"
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t"
  max_len=16384
  [ "$t" = router ] && max_len=4096
  [ "$t" = connection ] && max_len=8192
  start=$(date +%s)
  echo "fuzz $t: $RUNS inputs"
  status=0
  "./build-fuzz/tests/fuzz/pushbench_fuzz_$t" -runs="$RUNS" -max_len=$max_len -timeout=20 \
    -rss_limit_mb=2048 -print_final_stats=1 "build-fuzz/corpus/$t" "tests/fuzz/corpus/$t" \
    >"build-fuzz/fuzz-$t.log" 2>&1 || status=$?
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb|Done)|ERROR|SUMMARY" \
    "build-fuzz/fuzz-$t.log" || true
  [ "$status" -eq 0 ] || { echo "fuzz $t: FAILED (exit $status)"; exit 1; }
  echo "fuzz $t: $RUNS inputs in $(( $(date +%s) - start )) s, no failure"
done
