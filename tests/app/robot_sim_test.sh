#!/usr/bin/env bash
# pushbench robot-sim as a process: bad flags; a controller (a shell loop sending VEL at 30 Hz
# over bash's /dev/udp) killed with -9 mid-drive, after which the robot's log shows the deadman
# stop 200 ms after the last velocity it got; --die-after; SIGTERM. Every wait is for a state
# (a line in a file, a process gone), bounded only against a hang.
# Usage: robot_sim_test.sh PUSHBENCH ASSETS
set -u
PB=$1
export PUSHBENCH_ASSETS=$2
W=$(mktemp -d)
pids=()
trap 'kill -9 "${pids[@]}" 2> /dev/null; rm -rf "$W"' EXIT
fails=0 passes=0
check() {
  local name=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $name"; fails=$((fails + 1)); fi
}
# waits up to 60 s (a hang bound) for FILE to match REGEX
wait_for() {
  for _ in $(seq 600); do grep -qE -- "$2" "$1" 2> /dev/null && return 0; sleep 0.1; done
  return 1
}
expect_bad() {  # expect_bad REGEX ARGS...: exit 2 and the message
  local re=$1; shift
  "$PB" robot-sim "$@" > "$W/out" 2> "$W/err"
  local rc=$?
  check "robot-sim $* exits 2 (got $rc)" [ "$rc" -eq 2 ]
  check "robot-sim $* says '$re'" grep -qE -- "$re" "$W/err"
}
expect_bad '--port: must be in 0-65535' --object disk --port 70000
expect_bad '--drop: must be in \[0, 1\)' --object disk --drop 1.5
expect_bad '--delay-ms: must be in 0-10000' --object disk --delay-ms -5
expect_bad 'object' --port 0

expect_bad "--key FILE: the link's key.*or --insecure-link" --object disk --port 0
expect_bad "--key and --insecure-link: give one of them" --object disk --port 0 --key x --insecure-link
expect_bad "--port/--bind: udp: 'robot' is not an IPv4 address" --object disk --port 0 --insecure-link --bind robot

# A robot (PB1, so that bash can speak to it), and a controller that dies mid-drive.
"$PB" robot-sim --object disk --port 0 --camera-port -1 --insecure-link > "$W/sim.out" 2> "$W/sim.log" &
sim=$!; pids+=($sim)
check "robot-sim prints its address" wait_for "$W/sim.out" '^robot-sim: udp://127.0.0.1:[0-9]+ .*PB1, unauthenticated'
port=$(grep -oE '127.0.0.1:[0-9]+' "$W/sim.out" | cut -d: -f2)
# Bound to the loopback only: /proc/net/udp lists it as 0100007F:PORT (hex), not 00000000:PORT.
hexport=$(printf '%04X' "$port")
check "robot-sim listens on 127.0.0.1 only" grep -qE "^ *[0-9]+: 0100007F:$hexport " /proc/net/udp
check "... and never on every interface" bash -c "! grep -qE '^ *[0-9]+: 00000000:$hexport ' /proc/net/udp"
( i=1; while true; do echo "PB1 VEL $i 0.050000 0.000000" > "/dev/udp/127.0.0.1/$port"; i=$((i + 1)); sleep 0.033; done ) &
controller=$!; pids+=($controller)
check "the robot drives on the controller's commands" wait_for "$W/sim.log" 'driving v=0.050'
kill -9 $controller
wait $controller 2> /dev/null
check "the robot stops by itself" wait_for "$W/sim.log" 'stopped \(deadman'
line=$(grep -E 'stopped \(deadman: no VEL since t=[0-9]+ ms\)' "$W/sim.log" | head -1)
stop=$(echo "$line" | sed -E 's/^robot-sim: t=([0-9]+) ms.*/\1/')
last=$(echo "$line" | sed -E 's/.*since t=([0-9]+) ms.*/\1/')
echo "robot-sim: last VEL at $last ms, stopped at $stop ms"
# The robot acts at its physics steps: 8.3 ms at the scenes' 120 Hz.
check "... 200 ms after the last velocity, by the robot's clock (within an 8.3 ms physics step)" \
  [ $((stop - last)) -ge 200 -a $((stop - last)) -le 209 ]
kill -TERM $sim
for _ in $(seq 600); do kill -0 $sim 2> /dev/null || break; sleep 0.1; done
wait $sim; rc=$?
check "SIGTERM ends it, exit 0 (got $rc)" [ "$rc" -eq 0 ]

# A robot that dies by itself (served on every interface, PB1: it warns).
"$PB" robot-sim --object disk --port 0 --camera-port -1 --insecure-link --bind 0.0.0.0 --die-after 0.5 > "$W/die.out" 2> "$W/die.log" &
die=$!; pids+=($die)
for _ in $(seq 600); do kill -0 $die 2> /dev/null || break; sleep 0.1; done
wait $die; rc=$?
check "--die-after ends it, exit 3 (got $rc)" [ "$rc" -eq 3 ]
check "... and says so" grep -q 'dying (--die-after)' "$W/die.log"
check "PB1 on every interface warns: anyone can drive it" \
  grep -q 'warning: --insecure-link on 0.0.0.0: PB1 has no authentication; anyone who can reach this port can drive the robot' "$W/die.log"

echo "robot-sim: $passes passed, $fails failed"
[ "$fails" -eq 0 ] || sed 's/^/  log | /' "$W/sim.log" | tail -n 10
[ "$fails" -eq 0 ]
