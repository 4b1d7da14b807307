#!/usr/bin/env bash
# Installs the Debian packages (as root), configures and builds everything into build/.
# Warnings are errors under CI (CI=true).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DPUSHBENCH_WERROR=$werror \
  ${PUSHBENCH_CMAKE_ARGS:-} >/dev/null
cmake --build build -j "${JOBS:-2}"
