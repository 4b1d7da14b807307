#!/usr/bin/env bash
# pushbench serve as a process: bad flags, SIGTERM/SIGINT (robot stopped, strategy file finished,
# exit 0), kill -9 (at most the row in flight lost) and a restart that goes on from the file.
# Every wait is for a state (a line printed, rows on disk, a job ended), bounded by a deadline so
# that a hang fails instead of blocking.
set -u
PB=$1 ASSETS=$2
export PUSHBENCH_ASSETS=$ASSETS
fails=0 passes=0
tmp=$(mktemp -d)
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; rm -rf "$tmp"; }
trap cleanup EXIT
TOKEN=serve-test-token-77

check() {  # check DESCRIPTION CONDITION...
  local what=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $what"; fails=$((fails + 1)); fi
}

# wait_until SECONDS CMD...: polls CMD until it succeeds (the bound only stops a hang).
wait_until() {
  local limit=$1; shift
  local end=$((SECONDS + limit))
  until "$@"; do
    [ "$SECONDS" -ge "$end" ] && return 1
    sleep 0.05
  done
}

# start LOG ARGS...: starts serve in the background, waits for its URL; sets PID and URL.
start() {
  local log=$1; shift
  "$PB" serve --port 0 --token "$TOKEN" --strategies "$tmp/strategies" "$@" >"$log" 2>"$log.err" &
  PID=$!
  pids+=("$PID")
  wait_until 60 grep -q '^open http' "$log" || { echo "serve did not start:"; cat "$log" "$log.err"; return 1; }
  URL=$(sed -n 's/^open \(http:[^?]*\).*/\1/p' "$log")
}
api() { curl -s -H "Authorization: Bearer $TOKEN" "$@"; }
rows() { local n; n=$(grep -cvE '^(#|px,)' "$1" 2>/dev/null); echo "${n:-0}"; }
rows_at_least() { [ "$(rows "$1")" -ge "$2" ]; }
json_field() { sed -n "s/.*\"$1\":\([0-9]*\).*/\1/p"; }
samples_in_state() { api "${URL}api/state" | grep -o '"strategy":{[^}]*}' | json_field samples; }
job_idle() { api "${URL}api/state" | grep -q '"job":{"id":0,"name":"idle"'; }

# --- bad flags: exit 2 with one line naming the flag ---
expect_bad() {
  local pattern=$1; shift
  "$PB" serve "$@" >/dev/null 2>"$tmp/err" &
  local p=$!
  pids+=("$p")
  wait_until 30 bash -c "! kill -0 $p 2>/dev/null" || { echo "FAIL: serve $* did not exit"; fails=$((fails + 1)); return; }
  wait "$p"
  local code=$?
  if [ "$code" -eq 2 ] && grep -qE -- "$pattern" "$tmp/err"; then passes=$((passes + 1)); else
    echo "FAIL: serve $* -> exit $code, want 2 and '$pattern'"; sed 's/^/  | /' "$tmp/err"; fails=$((fails + 1))
  fi
}
mkdir -p "$tmp/strategies"
expect_bad 'refusing to serve beyond this machine without a token' --bind 0.0.0.0 --no-token --port 0
expect_bad -- '--port' --port 70000
expect_bad -- '--speed' --speed 0 --port 0
expect_bad -- '--token' --token 'a b;c' --port 0
expect_bad -- '--bind' --bind nowhere --port 0
expect_bad 'unknown|not found|no such' --object unicorn --port 0
start "$tmp/busy.log" --object disk || exit 1
busy_port=${URL##*:}; busy_port=${busy_port%/}
expect_bad 'cannot listen' --port "$busy_port"
kill -INT "$PID"; wait "$PID"; check "SIGINT while idle exits 0" [ $? -eq 0 ]

# --- the token from a file or the environment, out of ps ---
printf 'file-token-0123456789\n' >"$tmp/token"
chmod 644 "$tmp/token"
expect_bad -- '--token-file .*other users may read it; chmod 600' --token-file "$tmp/token" --port 0
chmod 600 "$tmp/token"
expect_bad -- '--token and --token-file' --token "$TOKEN" --token-file "$tmp/token" --port 0
PUSHBENCH_TOKEN='a b' expect_bad -- 'PUSHBENCH_TOKEN: 8 to 256' --port 0
# start_with LOG ARGS...: serve without --token; sets PID and the printed URL (token included).
start_with() {
  local log=$1; shift
  "$PB" serve --port 0 --strategies "$tmp/strategies" --object disk "$@" >"$log" 2>"$log.err" &
  PID=$!
  pids+=("$PID")
  wait_until 60 grep -q '^open http' "$log" || { echo "serve did not start:"; cat "$log" "$log.err"; return 1; }
  FULL_URL=$(sed -n 's/^open \(http:.*\)/\1/p' "$log")
}
start_with "$tmp/tf.log" --token-file "$tmp/token" || exit 1
check "the URL carries the file's token ($FULL_URL)" grep -q 'token=file-token-0123456789$' <<<"$FULL_URL"
check "the token is not on the command line" bash -c "! tr '\\0' ' ' </proc/$PID/cmdline | grep -q file-token"
check "the file's token is taken" bash -c "curl -s -o /dev/null -w '%{http_code}' -H 'Authorization: Bearer file-token-0123456789' '${FULL_URL%%\?*}api/state' | grep -q 200"
kill -INT "$PID"; wait "$PID"
PUSHBENCH_TOKEN=env-token-0123456789 start_with "$tmp/te.log" || exit 1
check "the URL carries \$PUSHBENCH_TOKEN ($FULL_URL)" grep -q 'token=env-token-0123456789$' <<<"$FULL_URL"
kill -INT "$PID"; wait "$PID"
# Beyond this machine over plain HTTP: it serves, and says that the token travels in clear text.
start_with "$tmp/lan.log" --bind 0.0.0.0 || exit 1
check "--bind 0.0.0.0 warns that the token travels in clear text" \
  grep -q 'warning: --bind 0.0.0.0 serves plain HTTP: the token travels in clear text' "$tmp/lan.log.err"
kill -INT "$PID"; wait "$PID"
start_with "$tmp/lo.log" || exit 1
check "... and on 127.0.0.1 it does not" bash -c "! grep -q 'clear text' '$tmp/lo.log.err'"
kill -INT "$PID"; wait "$PID"

# --- HTTPS: a self-signed certificate made here ---
openssl req -x509 -newkey rsa:2048 -nodes -keyout "$tmp/key.pem" -out "$tmp/cert.pem" -days 2 \
  -subj /CN=127.0.0.1 -addext "subjectAltName=IP:127.0.0.1,DNS:localhost" 2>/dev/null || exit 1
chmod 644 "$tmp/key.pem"
expect_bad -- "--tls-key $tmp/key.pem: other users may read it" --tls-cert "$tmp/cert.pem" --tls-key "$tmp/key.pem" --port 0
chmod 600 "$tmp/key.pem"
expect_bad -- '--tls-cert and --tls-key: give both' --tls-cert "$tmp/cert.pem" --port 0
expect_bad -- "--tls-cert $tmp/key.pem: " --tls-cert "$tmp/key.pem" --tls-key "$tmp/key.pem" --port 0
"$PB" serve --port 0 --token "$TOKEN" --strategies "$tmp/strategies" --object disk --bind 0.0.0.0 \
  --tls-cert "$tmp/cert.pem" --tls-key "$tmp/key.pem" >"$tmp/tls.log" 2>"$tmp/tls.log.err" &
PID=$!; pids+=("$PID")
wait_until 60 grep -q '^open https' "$tmp/tls.log" || { echo "serve --tls-cert did not start:"; cat "$tmp/tls.log" "$tmp/tls.log.err"; exit 1; }
TLS_URL=$(sed -n 's/^open \(https:[^?]*\).*/\1/p' "$tmp/tls.log")
HOSTPORT=${TLS_URL#https://}; HOSTPORT=${HOSTPORT%/}
check "over TLS it prints an https:// URL ($TLS_URL)" grep -qE '^https://127.0.0.1:[0-9]+/$' <<<"$TLS_URL"
check "... and no clear-text warning beyond this machine" bash -c "! grep -q 'clear text' '$tmp/tls.log.err'"
check "/api/state over TLS, the certificate checked" \
  bash -c "curl -s --cacert '$tmp/cert.pem' -o /dev/null -w '%{http_code}' -H 'Authorization: Bearer $TOKEN' '${TLS_URL}api/state' | grep -q 200"
check "the login cookie is Secure over TLS" \
  bash -c "curl -s --cacert '$tmp/cert.pem' -D - -o /dev/null '${TLS_URL}?token=$TOKEN' | grep -i '^set-cookie:' | grep -q '; Secure'"
check "a command from the page's https:// Origin is taken" \
  bash -c "curl -s --cacert '$tmp/cert.pem' -o /dev/null -w '%{http_code}' -X POST -H 'Authorization: Bearer $TOKEN' -H 'Content-Type: application/json' -H 'Origin: https://$HOSTPORT' -d '{\"k\": 5}' '${TLS_URL}api/params' | grep -q 200"
check "... and one from its http:// twin refused" \
  bash -c "curl -s --cacert '$tmp/cert.pem' -o /dev/null -w '%{http_code}' -X POST -H 'Authorization: Bearer $TOKEN' -H 'Content-Type: application/json' -H 'Origin: http://$HOSTPORT' -d '{\"k\": 5}' '${TLS_URL}api/params' | grep -q 403"
check "plain HTTP on the TLS port gets no answer" \
  bash -c "! curl -s -m 5 -H 'Authorization: Bearer $TOKEN' 'http://$HOSTPORT/api/state' | grep -q '\"ticks\"'"
kill -INT "$PID"; wait "$PID"; check "SIGINT ends the TLS server, exit 0" [ $? -eq 0 ]

# --- a collection, SIGTERM mid-way: exit 0 and a complete file ---
file="$tmp/strategies/disk.csv"
start "$tmp/a.log" --object disk --speed 200 || exit 1
r=$(api -X POST -d '{"samples": 400, "evaluate": false}' "${URL}api/collect")
check "collect accepted ($r)" grep -q '"job":1' <<<"$r"
check "rows reach the disk while collecting" wait_until 120 rows_at_least "$file" 40
kill -TERM "$PID"; wait "$PID"; code=$?
check "SIGTERM during a collection exits 0 (got $code)" [ "$code" -eq 0 ]
check "the log says the robot was stopped" grep -q 'SIGTERM: stopping the robot' "$tmp/a.log.err"
n1=$(rows "$file")
check "the finished file ends with a complete row" [ "$(tail -c 1 "$file" | od -An -tx1 | tr -d ' ')" = "0a" ]
check "the finished file carries the collection's summary" grep -q '^# samples_initial=' "$file"

# --- restart: the strategy is taken up, collection goes on; kill -9 loses at most one row ---
start "$tmp/b.log" --object disk --speed 200 || exit 1
check "a restart loads the $n1 samples" [ "$(samples_in_state)" = "$n1" ]
r=$(api -X POST -d '{"samples": 400, "evaluate": false}' "${URL}api/collect")
check "the second collect is accepted ($r)" grep -q '"ok":true' <<<"$r"
check "the collection goes on from the file" wait_until 120 rows_at_least "$file" $((n1 + 30))
kill -9 "$PID"; wait "$PID" 2>/dev/null
n2=$(rows "$file")
check "kill -9 keeps every completed row ($n2 >= $((n1 + 30)))" [ "$n2" -ge $((n1 + 30)) ]
start "$tmp/c.log" --object disk --speed 200 || exit 1
s3=$(samples_in_state)
check "after kill -9 the restart has every complete row ($s3 of $n2 rows)" bash -c "[ '$s3' -ge $((n2 - 1)) ] && [ '$s3' -le '$n2' ]"
check "and no job runs" job_idle
kill -INT "$PID"; wait "$PID"; check "SIGINT exits 0" [ $? -eq 0 ]

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
