# The CLI's end-to-end scripts' common part, sourced with their arguments (PUSHBENCH ASSETS DATA
# VISP_IMAGES): a scratch directory removed on exit, and the checks, each counting a pass or
# printing a FAIL with the command's output; finish prints the counts and fails when one failed.
set -u
PB=$1 ASSETS=$2 DATA=$3 VISP=$4
export PUSHBENCH_ASSETS=$ASSETS
fails=0 passes=0
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# expect CODE PATTERN CMD...: exit code must be CODE and stdout+stderr must match PATTERN.
expect() {
  local code=$1 pattern=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local got=$?
  if [ "$got" -ne "$code" ] || ! grep -qE -- "$pattern" "$tmp/out" "$tmp/err"; then
    echo "FAIL: $* -> exit $got (want $code), pattern '$pattern'"; sed 's/^/  | /' "$tmp/out" "$tmp/err" | head -20
    fails=$((fails + 1))
  else
    passes=$((passes + 1))
  fi
}
# stderr of a failing command must be one line, and nothing may crash (exit >= 128).
one_line_error() {
  "$@" >/dev/null 2>"$tmp/err"; local got=$?
  local lines; lines=$(wc -l <"$tmp/err")
  if [ "$got" -eq 0 ] || [ "$got" -ge 128 ] || [ "$lines" -ne 1 ]; then
    echo "FAIL: $* -> exit $got with $lines stderr lines"; sed 's/^/  | /' "$tmp/err"; fails=$((fails + 1))
  else
    passes=$((passes + 1))
  fi
}
# check_file PATH: the file exists and is not empty
check_file() {
  if [ -s "$1" ]; then passes=$((passes + 1)); else echo "FAIL: $1 missing or empty"; fails=$((fails + 1)); fi
}
# no_file PATH...: nothing (not even a partial file) under these names
no_file() {
  for f in "$@"; do
    if [ -e "$f" ]; then echo "FAIL: $f exists"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
  done
}
# finish: the counts, and the script's exit status.
finish() {
  echo "$passes passed, $fails failed"
  [ "$fails" -eq 0 ]
}
