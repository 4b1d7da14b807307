#!/usr/bin/env bash
# `pushbench track --camera /dev/videoN` on a real V4L2 device: the kernel's vivid driver, in a
# virtual machine (vm_run.sh), with its video output looped back to its video capture. A clip
# of a simulated delivery is played into the output (v4l2_feed) and read from the capture
# device through OpenCV's V4L2 backend, as a webcam is read. Asserts:
# - the closed loop's tracker (--ids) on the device gives the poses it gives on the clip's file,
#   within 1 mm (95 % of frames; see below), for frames all through the clip;
# - a node that is no camera, a camera that cannot give the calibrated frame size, and a camera
#   failing mid-stream (vivid's fatal streaming error) each give one clear error.
# Usage: v4l2_camera_test.sh PUSHBENCH V4L2_FEED ASSETS
set -u
PB=$(realpath "$1") FEED=$(realpath "$2")
export PUSHBENCH_ASSETS=$3
here=$(cd "$(dirname "$0")" && pwd)
fails=0 passes=0
W=$(mktemp -d)
# KEEP=1 keeps the work folder (the clip, the guest's outputs) for a look after a failure.
trap '[ -n "${KEEP:-}" ] && echo "kept $W" || rm -rf "$W"' EXIT
check() {  # check NAME CONDITION...: counts a pass, or prints FAIL with NAME
  local name=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $name"; fails=$((fails + 1)); fi
}
shows() { grep -qE -- "$2" "$1"; }

# On the host: the clip (a 12 s dipole delivery of the disk, seen by the simulated camera at
# 1280x720, the size of vivid's HDMI signal, so that nothing is scaled), its exact calibration,
# and the tracker's poses read from the file. sim.json is the usual 960x720 camera's.
sed 's/"resolution": \[960, 720\]/"resolution": [1280, 720]/' "$PUSHBENCH_ASSETS/scenes/fig10.json" > "$W/hd.json"
grep -q '"resolution": \[1280, 720\]' "$W/hd.json" || { echo "FAIL: fig10.json's camera is not 960x720 any more"; exit 1; }
"$PB" calibrate --exact --scene fig10 --out "$W/sim.json" > /dev/null || exit 1
"$PB" calibrate --exact --scene "$W/hd.json" --out "$W/hd-cal.json" > /dev/null || exit 1
"$PB" deliver --scene "$W/hd.json" --object disk --method dipole --goal=0.25,0.1 --start F --tracker camera \
  --camera-video "$W/clip.mp4" --time-limit 30 > /dev/null 2>&1 || { echo "FAIL: recording the clip"; exit 1; }
"$PB" track --camera "$W/clip.mp4" --calibration "$W/hd-cal.json" --ids 0,1,2 > "$W/file.csv" 2> /dev/null \
  || { echo "FAIL: tracking the clip's file"; exit 1; }

cat > "$W/guest.sh" << EOF
set -u
cd "$W"
cap=/dev/video0 out=/dev/video1
# Each part on a freshly loaded driver: vivid's loopback oopses on state an earlier part left.
# No crop, compose or scaler (ccs_*_mode=0): a camera's frame is its signal, as a webcam's is;
# with a scaler, OpenCV's first 640x480 request would leave a 640x480 picture in larger frames.
fresh() {
  rmmod vivid 2> /dev/null
  modprobe vivid ccs_cap_mode=0 ccs_out_mode=0 || { echo "cannot load vivid"; exit 10; }
  v4l2-ctl -d \$cap -D | grep -A2 'Device Caps' | grep -q 'Video Capture' || { echo "\$cap is not vivid's capture"; exit 11; }
  v4l2-ctl -d \$out -D | grep -A2 'Device Caps' | grep -q 'Video Output' || { echo "\$out is not vivid's output"; exit 11; }
}
run() { local name=\$1 limit=\$2; shift 2; timeout \$limit "\$@" > \$name.out 2> \$name.err; echo \$? > \$name.rc; }
# the clip through the loopback: HDMI output 0 -> HDMI input 0, both at 1280x720p60
fresh
v4l2-ctl -d \$cap -i 3 > /dev/null && v4l2-ctl -d \$out -o 1 > /dev/null && v4l2-ctl -d \$cap -c loop_video=1 || exit 12
for d in \$cap \$out; do
  v4l2-ctl -d \$d --get-dv-timings | grep -q 'Active width: 1280' || { echo "\$d: HDMI timings are not 1280 wide"; exit 13; }
done
# Every 4th frame of the clip (72) at 15 fps: under software emulation the reader takes about
# 25 ms a frame (100 ms when busy), and so still sees most frames written.
# The feed plays until the reader is done (it is killed below): had it stopped first (it once
# played for 280 s), a slow reader would wait for frames that no longer come.
timeout 1000 "$FEED" \$out \$cap clip.mp4 900 15 4 2> feed.err & feed=\$!
# 150 rows: the feed loops the 72 frames (4.8 s a round), so at 25 ms a row 150 rows still see
# most of them. The run ends when it has read them; its limit bounds a hang, not the speed: a
# guest on a host with both cores loaded read a row every 1-2 s and once took over 300 s.
run device 900 "$PB" track --camera \$cap --calibration hd-cal.json --ids 0,1,2 --frames 150
kill \$feed 2> /dev/null; wait \$feed
# a video node that captures nothing, and a radio. The limits bound a hang, not the speed: under
# software emulation on a loaded host, starting pushbench alone took tens of seconds, and a
# 60 s limit once cut both runs short (exit 124), which the checks then read as a wrong answer.
fresh
run output_node 180 "$PB" track --camera \$out --frames 1
run radio 180 "$PB" track --camera /dev/radio0 --frames 1
# the webcam input has fixed sizes (320x180 .. 3840x2160), none of them 960x720
run webcam 180 "$PB" track --camera \$cap --calibration sim.json --ids 0,1,2 --frames 5
# the camera fails while streaming (vivid's fatal streaming error: every VIDIOC_DQBUF fails).
# The fault comes once the stream runs, whatever the machine's speed: after the reader has
# written three frames (--json writes a line per frame, flushed); a fault before its first frame
# would end the run as "no frames could be read", one before STREAMON would be cleared by it.
# It is injected again every 2 s in case one was lost.
run failing 240 "$PB" track --camera \$cap --json &
reader=\$!
while kill -0 \$reader 2> /dev/null && [ "\$(cat failing.out 2> /dev/null | wc -l)" -lt 3 ]; do sleep 0.1; done
while kill -0 \$reader 2> /dev/null; do v4l2-ctl -d \$cap -c inject_fatal_streaming_error=1 2> /dev/null; sleep 2; done
wait
exit 0
EOF
# The machine's limit bounds a hang: the sum of the runs' limits above, and its boot.
bash "$here/vm_run.sh" "$W" 2000
rc=$?
if [ "$rc" -ne 0 ]; then
  echo "FAIL: the virtual machine's run (exit $rc):"; sed 's/^/  | /' "$W/guest.log" 2> /dev/null | tail -n 20
  exit 1
fi

# A run cut by its time limit (124) is reported as such, not as a wrong exit code.
code() {
  local got; got=$(cat "$W/$1.rc")
  [ "$got" = 124 ] && echo "  ($1 hit its time limit in the guest)"
  [ "$got" = "$2" ]
}
check "a video output node is not a camera (exit 2)" code output_node 2
check "  ... and says so" shows "$W/output_node.err" '/dev/video1: cannot open the camera'
check "a radio node is not a camera (exit 2)" code radio 2
check "  ... and says so" shows "$W/radio.err" '/dev/radio0: cannot open the camera'
check "a camera without the calibrated size (exit 2)" code webcam 2
check "  ... and says so" shows "$W/webcam.err" 'sim.json: calibrated for 960x720 px, the frames are [0-9]+x[0-9]+ \(the camera does not give the calibrated size\)'
check "the device run ends well (exit 0)" code device 0
check "a camera failing mid-stream fails the job (exit 1)" code failing 1
check "  ... and says so, after the frames it read" shows "$W/failing.err" '/dev/video0: the camera stopped delivering frames after ([3-9]|[1-9][0-9]+) frames'

# Every fresh pose from the device must be one the file gives, within 1 mm (robot and object),
# and the device must have shown at least half the frames fed (every 4th of the clip's, 72):
# 36. The feed does not wait for the reader, so how many it sees depends on the host's speed
# (about 60 idle, fewer when a frame takes the reader longer than the feed's 67 ms); half is
# enough to show frames from all through the clip.
# Allowed: 5 % of frames off by more, within 10 mm (the robot moves 7 mm between two frames
# fed). The cause is torn frames: vivid's loopback copies the output buffer line by line in one
# thread while its output thread may move on to the next buffer, more often the busier the
# host (1 frame of 279 on an idle machine, 7 of 276 under load). A camera does not do that; a
# tracker error would show on every frame, not on a few. Torn frames also leave rows without a
# fresh pose (a torn tag is not found, or its jump rejected): at least 80 % of the rows after
# the first must have both poses fresh (125 of 139 on a host with both cores loaded, 30 region
# detections rejected as jumps), where a tracker that lost the device's
# frames would give almost none.
awk -F, 'NR==FNR { if (FNR>1 && $9==1 && $10==1) { n++; rx[n]=$3; ry[n]=$4; ox[n]=$6; oy[n]=$7 } next }
  FNR>1 { rows++; if ($9==1 && $10==1) { started=1 } if (!started) next
          after++; if (!($9==1 && $10==1)) next; fresh++
          best=1e9; at=0
          for (i=1; i<=n; i++) { dr=sqrt(($3-rx[i])^2+($4-ry[i])^2); dobj=sqrt(($6-ox[i])^2+($7-oy[i])^2)
            d=(dr>dobj)?dr:dobj; if (d<best) { best=d; at=i } }
          if (best>worst) worst=best; if (best<0.001) near++; if (!(at in seen)) { seen[at]=1; distinct++ } }
  END { printf "device: %d rows, %d fresh of %d after the first; %d of the clip'"'"'s %d frames seen; %d within 1 mm, worst %.3f mm\n",
               rows, fresh, after, distinct, n, near, worst*1000
        exit !(rows >= 150 && fresh >= 0.8*after && distinct >= 36 && near >= 0.95*fresh && worst < 0.010) }' "$W/file.csv" "$W/device.out"
check "the device's poses are the file's, within 1 mm, all through the clip" [ $? -eq 0 ]

echo "v4l2 camera device: $passes passed, $fails failed"
[ "$fails" -eq 0 ] || { sed 's/^/  feed | /' "$W/feed.err"; sed 's/^/  device | /' "$W/device.err" | tail -n 5; }
[ "$fails" -eq 0 ]
