#!/usr/bin/env bash
# A module's include path reaches only what it may use:
#   include_probe.sh CXX INCLUDE_DIRS ALLOWED_HEADER FORBIDDEN_HEADER
# INCLUDE_DIRS (':'-separated) are a module's include directories as CMake compiles it; a file
# that includes ALLOWED_HEADER must compile, and one that includes FORBIDDEN_HEADER (a module it
# does not use) must fail for want of the file.
set -uo pipefail
cxx=$1 dirs=$2 ok=$3 bad=$4
flags=(-std=c++20 -fsyntax-only -x c++)
IFS=':' read -ra ds <<<"$dirs"
for d in "${ds[@]}"; do [ -n "$d" ] && flags+=(-I"$d"); done
if ! out=$(printf '#include "%s"\n' "$ok" | "$cxx" "${flags[@]}" - 2>&1); then
  echo "include_probe: $ok does not compile with the module's include path:"
  echo "$out" | head -5
  exit 1
fi
if out=$(printf '#include "%s"\n' "$bad" | "$cxx" "${flags[@]}" - 2>&1); then
  echo "include_probe: $bad compiles with the module's include path; it must not"
  exit 1
fi
if ! grep -q "No such file" <<<"$out"; then
  echo "include_probe: $bad failed, but not for want of the file:"
  echo "$out" | head -5
  exit 1
fi
echo "include_probe: $ok compiles, $bad is out of reach"
