#!/usr/bin/env bash
# The controller and the robot in two processes: pushbench robot-sim serves the
# simulated table's robot over udp:// and its ceiling camera as MJPEG over HTTP; pushbench
# deliver/collect drive it with --robot/--camera/--calibration in real time. Strategies are
# collected in-process first (seconds). Every wait is for a state (a line in a file, a process
# gone), bounded only against a hang.
# Usage: robot_link_test.sh PUSHBENCH ASSETS CASE
#   CASE: disk | lshape (a delivery, goal 20 cm away) | drop (10 % of datagrams lost each way) |
#         delay (50 ms added each way) | faults (bad flags, no robot, garbage, the robot dying,
#         the camera freezing, collection across processes) | check (robot-check) |
#         serve (the page's goal with --robot) | serial-disk | serial-lshape | serial-faults
#         (the same over serial: robot-sim's Create 2 on a pseudo-terminal) | hostile (a
#         stranger's datagrams, a burst of junk and another key; needs LINK_STRANGER, the
#         fourth argument) | unreachable (the robot's address loses its route mid-collection; in a
#         network namespace of its own)
# The UDP robots speak PB2 with one key made here; the controllers are given the same file.
set -u
# The unreachable case needs a network of its own (root): it runs again inside one.
if [ "${3:-}" = unreachable ] && [ -z "${PB_NETNS:-}" ]; then
  exec unshare --net env PB_NETNS=1 bash "$0" "$@"
fi
PB=$1
export PUSHBENCH_ASSETS=$2
CASE=$3
W=$(mktemp -d)
pids=()
trap 'kill -9 "${pids[@]}" 2> /dev/null; [ -n "${KEEP:-}" ] || rm -rf "$W"' EXIT
fails=0 passes=0
check() {
  local name=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $name"; fails=$((fails + 1)); fi
}
# The controller's "robot link lost ... for Q ms; N commands unanswered" in FILE: lost only once
# the robot has been silent 248 ms or more (the link's 250 ms, on whole milliseconds) while a
# period's worth of commands (7 at 30 Hz) went unanswered. How soon after that the controller
# notices depends on the machine's load, so that is asserted on a test clock
# (tests/link/link_plant_test.cpp), not here.
lost_after() { grep -oE 'for [0-9]+ ms|[0-9]+ commands unanswered' "$1" | head -2 | tr '\n' ' '; }
lost_after_silence() {
  local q n
  q=$(grep -oE 'for [0-9]+ ms' "$1" | head -1 | grep -oE '[0-9]+')
  n=$(grep -oE '[0-9]+ commands unanswered' "$1" | head -1 | grep -oE '[0-9]+')
  [ -n "$q" ] && [ -n "$n" ] && [ "$q" -ge 248 ] && [ "$n" -ge 7 ]
}
wait_for() {  # wait_for FILE REGEX: up to 60 s (a hang bound)
  for _ in $(seq 600); do grep -qE -- "$2" "$1" 2> /dev/null && return 0; sleep 0.1; done
  return 1
}
wait_until() {  # wait_until CMD...: until CMD succeeds, up to 60 s (a hang bound)
  for _ in $(seq 600); do "$@" && return 0; sleep 0.1; done
  return 1
}
wait_gone() {  # wait_gone PID: up to 600 s
  for _ in $(seq 6000); do kill -0 "$1" 2> /dev/null || return 0; sleep 0.1; done
  return 1
}
"$PB" calibrate --exact --out "$W/cal.json" > /dev/null || exit 1
KEY=$W/robot.key
"$PB" robot-key --out "$KEY" > /dev/null || exit 1

# start_sim NAME ARGS...: a robot-sim on free ports, with the key unless ARGS say --serial or
# --insecure-link; sets URL_$NAME, CAM_$NAME, PID_$NAME and LINK_$NAME (the controller's flags
# for its link: --key FILE, --insecure-link or none).
start_sim() {
  local name=$1; shift
  local link="--key $KEY"
  case " $* " in *" --serial "*) link="" ;; *" --insecure-link "*) link="--insecure-link" ;; esac
  eval "LINK_$name=\"$link\""
  [ "$link" = "--key $KEY" ] && set -- "$@" --key "$KEY"
  "$PB" robot-sim --camera-port 0 "$@" > "$W/$name.out" 2> "$W/$name.log" &
  local pid=$!
  pids+=($pid)
  eval "PID_$name=$pid"
  wait_for "$W/$name.out" '^robot-sim: camera http' || { echo "robot-sim $name did not start"; cat "$W/$name.log"; exit 1; }
  eval "URL_$name=$(grep -oE 'udp://[0-9.]+:[0-9]+|serial:/[^ ]+' "$W/$name.out")"
  eval "CAM_$name=$(grep -oE 'http://[^ ]+' "$W/$name.out")"
}
stop_sim() {  # stop_sim NAME: SIGTERM, wait for the true poses in its log
  local pid
  eval "pid=\$PID_$1"
  kill -TERM "$pid" 2> /dev/null
  wait_gone "$pid"
  wait "$pid" 2> /dev/null
}
# true_error NAME X Y: mm from the object's true marker position (robot-sim's last line) to X,Y
true_error() {
  local xy
  xy=$(grep -oE 'object marker -?[0-9.]+,-?[0-9.]+' "$W/$1.log" | tail -1 | sed -E 's/object marker //')
  awk -v p="$xy" -v gx="$2" -v gy="$3" 'BEGIN { split(p, a, ","); dx = a[1] - gx; dy = a[2] - gy;
    printf "%d", sqrt(dx * dx + dy * dy) * 1000 }'
}
rows() { local n; n=$(grep -cvE '^(#|px,)' "$1" 2> /dev/null); echo "${n:-0}"; }
wait_first_row() {  # wait_first_row CSV: until a strategy file holds a sample, up to 300 s
  for _ in $(seq 3000); do [ "$(rows "$1")" -ge 1 ] && return 0; sleep 0.1; done
  return 1
}
# collect_then_kill NAME OUT: collects on robot-sim NAME in the background and kills robot-sim
# with -9 (a robot losing power) once OUT holds a sample; sets rc to collect's exit code.
collect_then_kill() {
  local url cam pid link
  eval "url=\$URL_$1 cam=\$CAM_$1 pid=\$PID_$1 link=\$LINK_$1"
  # shellcheck disable=SC2086
  "$PB" collect --object disk --out "$2" --samples 400 --robot "$url" $link --camera "$cam" \
    --calibration "$W/cal.json" > /dev/null 2> "$W/$1.err" &
  local cpid=$!
  pids+=($cpid)
  wait_first_row "$2"
  kill -9 "$pid"
  wait "$pid" 2> /dev/null
  wait_gone "$cpid"
  wait "$cpid"
  rc=$?
}
strategy() {  # strategy OBJECT: collected in-process on the simulated table
  [ -f "$W/$1.csv" ] || "$PB" collect --object "$1" --out "$W/$1.csv" > /dev/null 2>&1 || exit 1
  echo "$W/$1.csv"
}

# deliver_across NAME OBJECT [robot-sim flags...]: a delivery 20 cm along x, through both
# processes; checks the controller's verdict and the truth in robot-sim's log.
deliver_across() {
  local name=$1 object=$2; shift 2
  local st
  st=$(strategy "$object")
  start_sim "$name" --object "$object" "$@"
  local url cam link
  eval "url=\$URL_$name cam=\$CAM_$name link=\$LINK_$name"
  local t0=$SECONDS
  # shellcheck disable=SC2086
  "$PB" deliver --object "$object" --strategy "$st" --goal 0.2,0 --time-limit 300 --json \
    --robot "$url" $link --camera "$cam" --calibration "$W/cal.json" > "$W/$name.json" 2> "$W/$name.err"
  local rc=$?
  stop_sim "$name"
  local err
  err=$(true_error "$name" 0.2 0)
  echo "$name: $object through $url ($*): exit $rc in $((SECONDS - t0)) s;" \
    "$(grep -oE '"(outcome|time|pushes)": [^,]+' "$W/$name.json" | tr '\n' ' ')true error ${err} mm"
  check "$name: deliver exits 0 (got $rc)" [ "$rc" -eq 0 ]
  check "$name: the controller says success" grep -q '"success": true' "$W/$name.json"
  check "$name: the object truly lies within 30 mm of the goal (${err} mm)" [ "${err:-9999}" -le 30 ]
  [ "$rc" -eq 0 ] || tail -5 "$W/$name.err"
}

case "$CASE" in
disk) deliver_across disk disk --port 0 ;;
lshape) deliver_across lshape L-shape --port 0 ;;
drop) deliver_across drop disk --port 0 --drop 0.1 --seed 7 ;;
delay) deliver_across delay disk --port 0 --delay-ms 50 ;;
serial-disk) deliver_across sdisk disk --serial ;;
serial-lshape) deliver_across slshape L-shape --serial ;;
serial-faults)
  # A Create 2 that loses power mid-collection: its line goes, the job fails, exit 1.
  start_sim sdie --object disk --serial
  # While it runs (its camera answers): a port that is no serial port.
  "$PB" deliver --object disk --strategy "$(strategy disk)" --robot serial:/dev/null \
    --camera "$CAM_sdie" --calibration "$W/cal.json" > /dev/null 2> "$W/snull.err"
  rc=$?
  check "serial:/dev/null exits 2 (got $rc)" [ "$rc" -eq 2 ]
  check "... naming it: not a serial port" grep -q 'serial:/dev/null: not a serial port' "$W/snull.err"
  collect_then_kill sdie "$W/slive.csv"
  echo "serial die: $(grep -E 'robot link lost' "$W/sdie.err")"
  check "serial die: collect exits 1 (got $rc)" [ "$rc" -eq 1 ]
  # Its pseudo-terminal goes with it, so the next write fails (EIO) before 250 ms of silence
  # would: every write is checked. (The silence rule over serial is link_plant_test's.)
  check "serial die: 'robot link lost', the write that failed once the robot was gone" \
    grep -qE 'robot link lost: a write to serial:/dev/pts/[0-9]+ failed \([0-4] of 5 bytes' "$W/sdie.err"
  check "serial die: the samples so far stay ($(rows "$W/slive.csv") rows)" [ "$(rows "$W/slive.csv")" -ge 1 ]
  "$PB" robot-sim --object disk --serial --drop 0.1 > /dev/null 2> "$W/sdrop.err"
  check "robot-sim --serial --drop exits 2" [ $? -eq 2 ]
  ;;
unreachable)
  # The robot's address loses its route while a collection runs (a Wi-Fi roam, an interface
  # going down): each send is refused with "No route to host", which loses that datagram as
  # the network might; the link is lost after its 250 ms of silence, the job ends with exit 1
  # and the samples stay. Here, in a network of this test's own, the robot lives on 10.7.7.7.
  ip link set lo up && ip addr add 10.7.7.7/32 dev lo || { echo "cannot set up the test's network"; exit 1; }
  start_sim unr --object disk --port 0 --bind 10.7.7.7
  check "robot-sim listens on 10.7.7.7 ($URL_unr)" grep -q '^udp://10.7.7.7:' <<< "$URL_unr"
  st=$W/unr.csv
  "$PB" collect --object disk --out "$st" --samples 400 --robot "$URL_unr" --key "$KEY" \
    --camera "$CAM_unr" --calibration "$W/cal.json" > /dev/null 2> "$W/unr.err" &
  cpid=$!
  pids+=($cpid)
  wait_first_row "$st"
  ip addr del 10.7.7.7/32 dev lo && ip route add unreachable 10.7.7.7/32
  wait_gone "$cpid"
  wait "$cpid"
  rc=$?
  echo "unreachable: exit $rc; $(grep -E 'robot link lost|cannot send' "$W/unr.err" | head -2)"
  check "unreachable: collect exits 1 (got $rc)" [ "$rc" -eq 1 ]
  check "unreachable: 'robot link lost' after its silence, not a send error" lost_after_silence "$W/unr.err"
  check "unreachable: no send error ends the job" bash -c "! grep -q 'cannot send' '$W/unr.err'"
  check "unreachable: the samples so far stay ($(rows "$st") rows)" [ "$(rows "$st")" -ge 1 ]
  check "unreachable: robot-sim's deadman stopped the robot" wait_for "$W/unr.log" 'deadman'
  ;;
faults)
  # Flags that do not go together, before any robot is touched.
  expect_bad() {  # expect_bad REGEX ARGS...
    local re=$1; shift
    "$PB" "$@" > "$W/bad.out" 2> "$W/bad.err"
    local rc=$?
    check "$* exits 2 (got $rc)" [ "$rc" -eq 2 ]
    check "$* says '$re'" grep -qE -- "$re" "$W/bad.err"
  }
  st=$(strategy disk)
  expect_bad '--robot: needs --camera' deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --key "$KEY"
  expect_bad '--camera: needs --calibration' deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --key "$KEY" --camera http://127.0.0.1:9/s
  # The link's key: none, both ways at once, a file others can read, a key on a serial link.
  expect_bad 'udp://127.0.0.1:9: needs --key FILE.*or --insecure-link' deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --camera x --calibration "$W/cal.json"
  expect_bad '--key and --insecure-link: give one of them' deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --key "$KEY" --insecure-link --camera x --calibration "$W/cal.json"
  cp "$KEY" "$W/open.key" && chmod 644 "$W/open.key"
  expect_bad "--key $W/open.key: other users may read it; chmod 600" deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --key "$W/open.key" --camera x --calibration "$W/cal.json"
  expect_bad "--key $W/open.key: other users may read it" robot-sim --object disk --port 0 --key "$W/open.key"
  expect_bad "serial cable has no key" deliver --object disk --strategy "$st" --robot serial:/dev/null --key "$KEY" --camera x --calibration "$W/cal.json"
  expect_bad "--key FILE: the link's key.*or --insecure-link" robot-sim --object disk --port 0
  expect_bad "not overwritten" robot-key --out "$KEY"
  expect_bad 'neither udp://HOST:PORT nor serial:' deliver --object disk --strategy "$st" --robot tcp://1.2.3.4:5 --camera x --calibration "$W/cal.json"
  expect_bad '--camera and --calibration go with --robot' deliver --object disk --strategy "$st" --camera http://127.0.0.1:9/s
  expect_bad '--start: with --robot' collect --object disk --out "$W/x.csv" --start A --robot udp://127.0.0.1:9 --key "$KEY" --camera x --calibration "$W/cal.json"
  expect_bad '--freeze-camera: give AT,FOR' robot-sim --object disk --freeze-camera 1,-1
  expect_bad '--speed: a robot over its link runs in real time' serve --object disk --port 0 --no-token --speed 4 --robot udp://127.0.0.1:9 --key "$KEY" --camera x --calibration "$W/cal.json"
  expect_bad '--collect-first: collects on the simulated table' serve --object disk --port 0 --no-token --collect-first 100 --robot udp://127.0.0.1:9 --key "$KEY" --camera x --calibration "$W/cal.json"
  expect_bad '--robot: required' robot-check --object disk
  start_sim f --object disk --port 0
  # No camera there; a camera but nobody on the robot's port; a robot that answers garbage.
  expect_bad 'cannot connect' deliver --object disk --strategy "$st" --robot "$URL_f" --key "$KEY" --camera http://127.0.0.1:1/stream.mjpg --calibration "$W/cal.json"
  expect_bad 'no PB2 robot answers' deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --key "$KEY" --camera "$CAM_f" --calibration "$W/cal.json"
  expect_bad 'no robot answers' deliver --object disk --strategy "$st" --robot udp://127.0.0.1:9 --insecure-link --camera "$CAM_f" --calibration "$W/cal.json"
  node -e "const s = require('dgram').createSocket('udp4');
    s.on('message', (m, r) => s.send('HELLO ' + m, r.port, r.address));
    s.bind(0, '127.0.0.1', () => console.log('port ' + s.address().port));" > "$W/garbage.out" &
  pids+=($!)
  wait_for "$W/garbage.out" '^port [0-9]+' || exit 1
  gport=$(grep -oE '[0-9]+' "$W/garbage.out")
  expect_bad 'answers, but not in the PB1 protocol' deliver --object disk --strategy "$st" --robot "udp://127.0.0.1:$gport" --insecure-link --camera "$CAM_f" --calibration "$W/cal.json"
  expect_bad "no PB2 robot answers.*it sent during the handshake: 'HELLO PB2 HELLO" deliver --object disk --strategy "$st" --robot "udp://127.0.0.1:$gport" --key "$KEY" --camera "$CAM_f" --calibration "$W/cal.json"
  stop_sim f

  # The camera freezes for 1 s mid-delivery: the robot stops, then goes on and delivers.
  start_sim freeze --object disk --port 0 --freeze-camera 6,1
  "$PB" deliver --object disk --strategy "$st" --goal 0.2,0 --time-limit 300 --json \
    --robot "$URL_freeze" --key "$KEY" --camera "$CAM_freeze" --calibration "$W/cal.json" > "$W/freeze.json" 2> "$W/freeze.err"
  rc=$?
  stop_sim freeze
  check "freeze: deliver still succeeds (exit $rc)" [ "$rc" -eq 0 ]
  frozen=$(grep -E 'camera frozen' "$W/freeze.log" | head -1)
  last_frame=$(echo "$frozen" | sed -E 's/.*last frame sent at t=([0-9]+) ms.*/\1/')
  at=$(echo "$frozen" | sed -E 's/^robot-sim: t=([0-9]+) ms.*/\1/')
  # The wheels after the last frame: by 250 ms after it the robot stands, and it stands until the
  # camera sends again. The deadman counts 100 ms from the last pose the controller read; the
  # frame's way to that (JPEG over loopback, decoding, detection) and robot-sim's loop add 15-20
  # ms on an idle machine (stops 115-118 ms after the last frame) and 50 ms with a build and two
  # `yes` beside it (152 ms): 250 ms bounds that way at 150 ms. It may have started a motion in
  # the first 100 ms (the last pose was fresh then).
  verdict=$(awk -v f="$last_frame" -v a="$at" -F'[= ]' '/robot-sim: t=/ { ms = $3 + 0 }
    /driving|stopped/ {
      if (ms <= f) { driving = ($0 ~ /driving/) }
      else if (ms <= f + 250) { driving = ($0 ~ /driving/); if (!driving && !stop) stop = ms }
      else if (ms < a + 1000 && $0 ~ /driving/) moved = ms }
    END { printf "%s %s %s", (driving ? "driving" : "standing"), (stop ? stop : "-"), (moved ? moved : "-") }' "$W/freeze.log")
  read -r at_bound stop moved <<< "$verdict"
  echo "freeze: frozen at $at ms, last frame $last_frame ms; at +250 ms the robot was $at_bound" \
    "(a stop at ${stop} ms$( [ "$stop" != - ] && echo ", $((stop - last_frame)) ms after the last frame"))"
  check "freeze: 250 ms after the last frame the robot stands" [ "$at_bound" = standing ]
  check "freeze: ... and stands while the camera is frozen (moved at ${moved})" [ "$moved" = - ]

  # The robot process dies mid-collection: the job fails, exit 1, the samples so far stay.
  start_sim die --object disk --port 0
  collect_then_kill die "$W/live.csv"
  echo "die: $(grep -E 'robot link lost' "$W/die.err")"
  check "die: collect exits 1 (got $rc)" [ "$rc" -eq 1 ]
  check "die: it says 'robot link lost'" grep -q 'robot link lost' "$W/die.err"
  check "die: ... after 248 ms of silence with 7 commands unanswered ($(lost_after "$W/die.err"))" \
    lost_after_silence "$W/die.err"
  check "die: the samples collected across processes stay ($(rows "$W/live.csv") rows)" [ "$(rows "$W/live.csv")" -ge 1 ]
  # The file is a strategy the learned delivery takes (exit 2 would be a file refused) and pushes
  # with; a few samples need not deliver the disk.
  "$PB" deliver --object disk --strategy "$W/live.csv" --goal 0.1,0 --json > "$W/reload.json" 2> "$W/reload.err"
  reload_rc=$?
  check "die: ... and load as a strategy (exit $reload_rc: $(head -c 200 "$W/reload.err"))" [ "$reload_rc" -le 1 ]
  check "die: ... which pushes the disk ($(grep -oE '"pushes": [0-9]+' "$W/reload.json"))" \
    grep -qE '"pushes": [1-9]' "$W/reload.json"
  ;;
serve)
  # The operator's way: serve with --robot, a goal posted as the page posts it.
  st=$(strategy disk)
  start_sim srv --object disk --port 0
  "$PB" serve --object disk --strategy "$st" --port 0 --no-token --robot "$URL_srv" --key "$KEY" \
    --camera "$CAM_srv" --calibration "$W/cal.json" > "$W/serve.out" 2> "$W/serve.err" &
  spid=$!
  pids+=($spid)
  wait_for "$W/serve.out" '^open http' || { cat "$W/serve.err"; exit 1; }
  url=$(sed -n 's/^open \(http:[^?]*\).*/\1/p' "$W/serve.out")
  check "serve names the robot" grep -q "robot $URL_srv" "$W/serve.out"
  r=$(curl -s -X POST -H 'Content-Type: application/json' -d '{"x": 0.2, "y": 0}' "${url}api/goal")
  check "the goal is taken ($r)" grep -q '"ok":true' <<< "$r"
  for _ in $(seq 3000); do
    curl -s "${url}api/state" > "$W/state.json"
    grep -q '"kind":"deliver"' "$W/state.json" && break
    sleep 0.1
  done
  result=$(grep -oE '\{[^{}]*"kind":"deliver"[^{}]*\}' "$W/state.json")
  echo "serve: $result"
  check "serve: the delivery succeeded" grep -q '"outcome":"success"' <<< "$result"
  kill -TERM $spid
  wait_gone $spid
  wait $spid
  rc=$?
  check "serve: SIGTERM ends it, exit 0 (got $rc)" [ "$rc" -eq 0 ]
  stop_sim srv
  err=$(true_error srv 0.2 0)
  check "serve: the object truly lies within 30 mm of the goal (${err} mm)" [ "${err:-9999}" -le 30 ]
  check "serve: the robot was told to stop at the end" bash -c "tail -3 '$W/srv.log' | grep -q 'stopped'"
  ;;
check)
  # robot-check on a clean link, and on one losing 10 % each way (19 % of round trips).
  for drop in 0 0.1; do
    n=c${drop/./}  # a name bash can use in a variable
    start_sim "$n" --object disk --port 0 --drop "$drop" --seed 3
    eval "url=\$URL_$n cam=\$CAM_$n"
    "$PB" robot-check --object disk --robot "$url" --key "$KEY" --camera "$cam" --calibration "$W/cal.json" \
      --json > "$W/check$drop.json" 2> "$W/check$drop.err"
    rc=$?
    stop_sim "$n"
    echo "robot-check, drop $drop: exit $rc; $(tr -d ' \n' < "$W/check$drop.json" | grep -oE '"link":\{[^}]*\}|"loop":\{[^}]*\}' | tr '\n' ' ')"
    check "robot-check (drop $drop) exits 0 (got $rc)" [ "$rc" -eq 0 ]
    [ "$rc" -eq 0 ] || sed 's/^/  robot-check | /' "$W/check$drop.err" | tail -n 5
    ratios=$(grep -oE '"ratio": [0-9.e+-]+' "$W/check$drop.json" | grep -oE '[0-9.e+-]+$' | tr '\n' ' ')
    check "robot-check (drop $drop): four moving segments, tracked within 5 % of the command ($ratios)" \
      awk -v r="$ratios" 'BEGIN { n = split(r, a, " "); if (n != 4) exit 1;
        for (i = 1; i <= n; i++) if (a[i] < 0.95 || a[i] > 1.05) exit 1 }'
    loss=$(grep -oE '"loss": [0-9.e+-]+' "$W/check$drop.json" | grep -oE '[0-9.e+-]+$')
    if [ "$drop" = 0 ]; then
      check "robot-check: no loss on a clean link ($loss)" awk -v l="$loss" 'BEGIN { exit !(l == 0) }'
    else
      check "robot-check: 10 % each way is 19 % of round trips, measured within 9-30 % ($loss)" \
        awk -v l="$loss" 'BEGIN { exit !(l >= 0.09 && l <= 0.30) }'
    fi
  done
  # robot-check on a Create 2: the stream's rate and the command-to-wheel pulses.
  start_sim cs --object disk --serial
  "$PB" robot-check --object disk --robot "$URL_cs" --camera "$CAM_cs" --calibration "$W/cal.json" \
    --json > "$W/checks.json" 2> "$W/checks.err"
  rc=$?
  stop_sim cs
  echo "robot-check, serial: exit $rc; $(tr -d ' \n' < "$W/checks.json" | grep -oE '"link":\{[^}]*\}')"
  check "robot-check (serial) exits 0 (got $rc)" [ "$rc" -eq 0 ]
  hz=$(grep -oE '"stream_frames_per_s": [0-9.e+-]+' "$W/checks.json" | grep -oE '[0-9.e+-]+$')
  check "robot-check (serial): the stream at 60-70 frames/s ($hz; 66.7 sent)" \
    awk -v h="$hz" 'BEGIN { exit !(h >= 60 && h <= 70) }'
  p99=$(grep -oE '"command_to_wheel_p99_ms": [0-9.e+-]+' "$W/checks.json" | grep -oE '[0-9.e+-]+$')
  check "robot-check (serial): 12 pulses timed, command to wheel p99 under 100 ms ($p99)" \
    bash -c "grep -q '\"command_to_wheel_pulses\": 12' '$W/checks.json' && awk -v p='$p99' 'BEGIN { exit !(p > 0 && p < 100) }'"

  # A controller started again on the same robot (its count restarts at 1): its handshake opens
  # a new session.
  start_sim again --object disk --port 0
  for run in 1 2; do
    "$PB" robot-check --object disk --robot "$URL_again" --key "$KEY" --camera "$CAM_again" \
      --calibration "$W/cal.json" --json > "$W/again$run.json" 2> "$W/again$run.err"
    rc=$?
    check "robot-check run $run on one robot exits 0 (got $rc)" [ "$rc" -eq 0 ]
    check "... its link lost nothing" grep -q '"loss": 0.0' "$W/again$run.json"
  done
  stop_sim again
  "$PB" robot-check --object disk > "$W/bad.out" 2> "$W/bad.err"
  check "robot-check without --robot exits 2" [ $? -eq 2 ]
  check "... naming --robot" grep -q -- '--robot' "$W/bad.err"
  ;;
hostile)
  STRANGER=${4:?hostile needs link_stranger as the fourth argument}
  st=$(strategy disk)
  refused_in_all() { grep -oE '[0-9]+ refused in all' "$W/$1.log" | tail -1 | grep -oE '^[0-9]+'; }
  # A delivery while a stranger's socket sends PB1's HB 1, VEL and STOP 4294967295 and PB2
  # lookalikes to the robot about every millisecond: ignored, and the delivery succeeds.
  start_sim h --object disk --port 0
  "$STRANGER" "${URL_h##*:}" stranger > "$W/stranger.out" &
  stranger_pid=$!
  pids+=($stranger_pid)
  wait_for "$W/stranger.out" '^stranger: sending' || exit 1
  "$PB" deliver --object disk --strategy "$st" --goal 0.2,0 --time-limit 300 --json \
    --robot "$URL_h" --key "$KEY" --camera "$CAM_h" --calibration "$W/cal.json" > "$W/h.json" 2> "$W/h.err"
  rc=$?
  kill "$stranger_pid"
  n=$(refused_in_all h)
  echo "stranger: deliver exit $rc, $(grep -oE '"(outcome|time)": [^,]+' "$W/h.json" | tr '\n' ' ')robot-sim refused ${n:-0} datagrams"
  check "stranger: the delivery succeeds (exit $rc)" [ "$rc" -eq 0 ]
  check "stranger: ... and says so" grep -q '"success": true' "$W/h.json"
  check "stranger: robot-sim refused the stranger's datagrams (${n:-0}, at least 1000)" [ "${n:-0}" -ge 1000 ]
  lines=$(grep -c 'refused a datagram' "$W/h.log")
  check "stranger: ... logging at most one line a second ($lines lines)" [ "$lines" -le $((SECONDS + 1)) ]
  check "stranger: no session but the controller's was opened" \
    [ "$(grep -c 'session .* opened by' "$W/h.log")" -eq 1 ]

  # Another key: the controller fails at the handshake, exit 2, and the robot never drives.
  "$PB" robot-key --out "$W/other.key" > /dev/null
  before=$(grep -c 'driving' "$W/h.log")
  "$PB" deliver --object disk --strategy "$st" --goal 0.1,0 --robot "$URL_h" --key "$W/other.key" \
    --camera "$CAM_h" --calibration "$W/cal.json" > /dev/null 2> "$W/wrong.err"
  rc=$?
  echo "another key: exit $rc: $(head -c 200 "$W/wrong.err")"
  check "another key: exit 2 (got $rc)" [ "$rc" -eq 2 ]
  check "another key: ... saying the robot refuses the key" grep -q 'refuses the handshake: --key is not the key it was given' "$W/wrong.err"
  check "another key: the robot stayed standing" [ "$(grep -c 'driving' "$W/h.log")" -eq "$before" ]
  # A robot that answers every command, but always that it stands (PB1, its own process; the
  # camera is robot-sim's): the collection fails as refused, exit 1, the file kept.
  node -e "const s = require('dgram').createSocket('udp4');
    s.on('message', (m, r) => { const f = m.toString().trim().split(' ');
      if (f[0] === 'PB1' && f.length > 2) s.send('PB1 ACK ' + f[2] + ' 0 0.000000 0.000000 0 1\n', r.port, r.address); });
    s.bind(0, '127.0.0.1', () => console.log('port ' + s.address().port));" > "$W/stands.out" &
  pids+=($!)
  wait_for "$W/stands.out" '^port [0-9]+' || exit 1
  sport=$(grep -oE '[0-9]+' "$W/stands.out")
  "$PB" collect --object disk --out "$W/refused.csv" --samples 50 --robot "udp://127.0.0.1:$sport" \
    --insecure-link --camera "$CAM_h" --calibration "$W/cal.json" > /dev/null 2> "$W/refused.err"
  rc=$?
  echo "a robot that stands: exit $rc: $(grep -oE 'robot refused: [^(]*' "$W/refused.err" | head -1)"
  check "a robot that stands: collect exits 1 (got $rc)" [ "$rc" -eq 1 ]
  check "... saying the robot refused" grep -q 'robot refused: it answers that it stands (stopped 1) to 3 velocity commands in a row' "$W/refused.err"
  check "... and its strategy file stays, a strategy" grep -q '^# pushbench strategy v1' "$W/refused.csv"
  stop_sim h

  # 100,000 junk datagrams in one burst while a controller drives; the controller is killed in
  # the burst: the deadman still stops the robot 200 ms after its last VEL, and robot-sim goes
  # on answering the next controller, which delivers.
  start_sim fl --object disk --port 0
  "$PB" deliver --object disk --strategy "$st" --goal 0.2,0 --time-limit 300 \
    --robot "$URL_fl" --key "$KEY" --camera "$CAM_fl" --calibration "$W/cal.json" > /dev/null 2> "$W/fl1.err" &
  dpid=$!
  pids+=($dpid)
  wait_for "$W/fl.log" 'driving' || { echo "the first controller never drove"; tail "$W/fl1.err"; }
  "$STRANGER" "${URL_fl##*:}" flood 100000 > "$W/flood.out" &
  fpid=$!
  # Killed while the robot drives (its last wheel line says so), not between two pushes.
  last_drives() { grep -E 'driving|stopped' "$W/fl.log" | tail -1 | grep -q driving; }
  wait_until last_drives
  kill -9 "$dpid"
  wait "$fpid"
  check "flood: 100,000 sent" grep -q '^sent 100000' "$W/flood.out"
  # The first stop after the last drive: the dead controller's.
  first_stop() { awk '/driving/ { d = ""; next } /stopped/ && d == "" { d = $0 } END { print d }' "$W/fl.log"; }
  stopped_after_drive() { [ -n "$(first_stop)" ]; }
  wait_until stopped_after_drive
  dead=$(first_stop)
  gap=$(echo "$dead" | sed -E 's/^robot-sim: t=([0-9]+) ms: .*since t=([0-9]+) ms.*/\1 \2/' | awk '{ print $1 - $2 }')
  echo "flood: the robot's last stop: $dead"
  check "flood: the deadman stopped the robot 200-210 ms after the dead controller's last VEL (${gap:-none})" \
    bash -c "[ -n '$gap' ] && [ '$gap' -ge 200 ] && [ '$gap' -le 210 ]"
  "$PB" deliver --object disk --strategy "$st" --goal 0.25,0.05 --time-limit 300 --json \
    --robot "$URL_fl" --key "$KEY" --camera "$CAM_fl" --calibration "$W/cal.json" > "$W/fl2.json" 2> "$W/fl2.err"
  rc=$?
  stop_sim fl
  n=$(refused_in_all fl)
  echo "flood: the next controller: exit $rc; $(grep -E 'refused in all \(' "$W/fl.log")"
  check "flood: the next controller delivers (exit $rc)" [ "$rc" -eq 0 ]
  # The kernel drops what overflows robot-sim's socket; what came was refused, not obeyed.
  check "flood: robot-sim refused the junk it received (${n:-0} >= 1000)" [ "${n:-0}" -ge 1000 ]
  ;;
*) echo "unknown case $CASE"; exit 2 ;;
esac

echo "robot link ($CASE): $passes passed, $fails failed"
[ "$fails" -eq 0 ] || for f in "$W"/*.log; do echo "== $f"; tail -n 8 "$f"; done
[ "$fails" -eq 0 ]
