#!/usr/bin/env bash
# CLI contract with the camera in the loop: a delivery tracked on simulated frames, calibration
# from the board, the clip read back, still images and a real photograph, and the images the
# detector cannot take. Exit 0 success, 1 job failed, 2 bad input; one clear line per error.
source "$(dirname "$0")/cli_lib.sh" "$@"

# A figure of the table: an image of the wrong size for the scene's camera.
expect 0 'wrote .*f10.png' "$PB" figure layout --scene fig10 --out "$tmp/f10.png"
expect 0 'SUCCESS' "$PB" deliver --scene fig10 --object disk --method dipole --goal=0.25,0.1 --start F --tracker camera --camera-video "$tmp/clip.mp4" --track-log "$tmp/live.csv" --time-limit 30
expect 0 'exact calibration' "$PB" calibrate --scene fig10 --exact --out "$tmp/sim.json" --frame "$tmp/cam0.png"
expect 0 'frames' "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/sim.json"
# calibrating from the board in that frame recovers the camera: poses agree with the exact one
expect 0 'wrote .*board.json: 8 board markers, corner reprojection error 0\.[0-4][0-9]* px' "$PB" calibrate --scene fig10 --image "$tmp/cam0.png" --out "$tmp/board.json"
if grep -q 'uncertain' "$tmp/out" "$tmp/err"; then echo "FAIL: the default board was said to leave the distortion uncertain"; fails=$((fails + 1)); else passes=$((passes + 1)); fi
expect 0 'distortion k1 -0\.0300 k2 0\.0000 \(the scene.s\)' "$PB" calibrate --scene fig10 --image "$tmp/cam0.png" --keep-distortion --out "$tmp/board_kept.json"
"$PB" track --json --calibration "$tmp/board.json" "$tmp/cam0.png" > "$tmp/p_board.json" 2>/dev/null
"$PB" track --json --calibration "$tmp/sim.json" "$tmp/cam0.png" > "$tmp/p_exact.json" 2>/dev/null
paste -d'\n' <(grep -o '"x":[-0-9.e]*,"y":[-0-9.e]*' "$tmp/p_board.json") <(grep -o '"x":[-0-9.e]*,"y":[-0-9.e]*' "$tmp/p_exact.json") |
  tr -d '"xy:' | awk -F, 'NR%2 { a=$1; b=$2; next } { d=sqrt((a-$1)^2+(b-$2)^2); if (d>m) m=d; n++ } END { exit !(n >= 10 && m < 0.001) }' \
  && passes=$((passes + 1)) || { echo "FAIL: board calibration poses differ from the exact calibration by 1 mm or more"; fails=$((fails + 1)); }
echo '{"markers": [{"id": 50, "at": [0, 0]}, {"id": 51, "at": [0.1, 0]}, {"id": 52, "at": [0, 0.1]}, {"id": 53, "at": [0.1, 0.1]}]}' > "$tmp/otherboard.json"
expect 2 'found 0 board markers, need 4 \(missing: 50, 51, 52, 53\)' "$PB" calibrate --scene fig10 --image "$tmp/cam0.png" --board "$tmp/otherboard.json" --out "$tmp/nob.json"
expect 2 'f10.png: 1200x867 px, but scene fig10' "$PB" calibrate --scene fig10 --image "$tmp/f10.png" --out "$tmp/nob.json"
echo '{"markers": [{"id": 3, "at": [0, 0]}, {"id": 3, "at": [1, 0]}]}' > "$tmp/dupboard.json"
expect 2 'dupboard.json: markers\[1\]: id 3 appears twice' "$PB" calibrate --scene fig10 --image "$tmp/cam0.png" --board "$tmp/dupboard.json" --out "$tmp/x.json"
"$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/sim.json" > "$tmp/replay.csv" 2>/dev/null
# the clip read back gives the poses the live tracker saw, within 1 mm
awk -F, 'NR==FNR { if (FNR>1 && $9==1) { rx[$1]=$3; ry[$1]=$4 } if (FNR>1 && $10==1) { ox[$1]=$6; oy[$1]=$7 } next }
  FNR>1 { k=$1; if ($3==0 && (k in rx)) d=sqrt(($4-rx[k])^2+($5-ry[k])^2); else if ($3==1 && (k in ox)) d=sqrt(($4-ox[k])^2+($5-oy[k])^2); else next; n++; if (d>m) m=d }
  END { exit !(n > 400 && m < 0.001) }' "$tmp/live.csv" "$tmp/replay.csv" && passes=$((passes + 1)) || { echo "FAIL: replayed poses differ by 1 mm or more"; fails=$((fails + 1)); }
# ... and so does the closed loop's own tracker (--ids), fresh in every frame but a few
"$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/sim.json" --ids 0,1,2 > "$tmp/ids.csv" 2>/dev/null
awk -F, 'NR==FNR { if (FNR>1) { rf[$1]=$9; rx[$1]=$3; ry[$1]=$4; of[$1]=$10; ox[$1]=$6; oy[$1]=$7 } next }
  FNR>1 { n++; fr+=$9; fo+=$10; if ($9==1 && rf[$1]==1) { d=sqrt(($3-rx[$1])^2+($4-ry[$1])^2); if (d>m) m=d; k++ }
          if ($10==1 && of[$1]==1) { d=sqrt(($6-ox[$1])^2+($7-oy[$1])^2); if (d>m) m=d; k++ } }
  END { exit !(n > 250 && fr >= 0.99*n && fo >= 0.99*n && k > 500 && m < 0.001) }' "$tmp/live.csv" "$tmp/ids.csv" \
  && passes=$((passes + 1)) || { echo "FAIL: track --ids on the clip differs from the live tracker by 1 mm or more"; fails=$((fails + 1)); }
expect 0 '"robot":\{"x":-?[0-9.e-]+,"y":-?[0-9.e-]+,"theta":-?[0-9.e-]+,"fresh":true\}' "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/sim.json" --ids 0,1,2 --json --frames 3
expect 2 '--ids: needs --camera SOURCE and --calibration' "$PB" track --camera "$tmp/clip.mp4" --ids 0,1,2
expect 2 "--ids: expected three marker IDs ROBOT,OBJECT,GOAL \(e.g. 0,1,2\), got '0,1'" "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/sim.json" --ids 0,1
sed 's/"width": *960/"width": 640/' "$tmp/sim.json" > "$tmp/small.json"
expect 2 'small.json: calibrated for 640x720 px, the frames are 960x720' "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/small.json" --ids 0,1,2
expect 2 '--ids: the three marker IDs must differ' "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/sim.json" --ids 0,1,1
expect 0 '"detections":\[\{"id":0,"family":"tag36h11","corners":\[\[[0-9.]+,[0-9.]+\],' "$PB" track --camera "$tmp/clip.mp4" --frames 1 --json
# a still image (a frame of the clip saved as PNG): IDs and corners
expect 0 '"detections":\[\{"id":[0-9]+,"family":"tag36h11","corners"' "$PB" track --json "$tmp/cam0.png"
expect 0 'id 1 tag36h11 margin' "$PB" track "$tmp/cam0.png"
# a real photograph (ViSP's, from visp-images-data): its twelve tags, IDs 8 to 19, and no other
"$PB" track --json "$VISP/AprilTag/AprilTag.pgm" > "$tmp/real.json" 2>"$tmp/real.err"
if [ "$(grep -o '"id":[0-9]*' "$tmp/real.json" | sort -t: -k2 -n | tr '\n' ' ')" = "$(seq 8 19 | sed 's/^/"id":/' | tr '\n' ' ')" ]; then
  passes=$((passes + 1)); else echo "FAIL: track on the real photograph"; sed 's/^/  | /' "$tmp/real.json" "$tmp/real.err"; fails=$((fails + 1)); fi
# every job runs with the camera tracker
expect 0 'wrote .*cam3.csv: 3 samples' "$PB" collect --object disk --samples 3 --no-sync --tracker camera --out "$tmp/cam3.csv"
expect 0 '\| F \| [0-9]+ \|$' "$PB" experiment table --tracker camera --objects disk --starts F --trials 1 --methods dipole --strategies "$tmp/s" --out "$tmp/tcam"
# bad input: one clear line, exit 2
echo "not an image" > "$tmp/junk.jpg"
expect 2 'junk.jpg: not an image' "$PB" track "$tmp/junk.jpg"
expect 2 'no such image' "$PB" track "$tmp/none.jpg"
expect 2 'no such video' "$PB" track --camera "$tmp/none.mp4"
expect 2 'no such camera device|cannot open the camera' "$PB" track --camera /dev/video97
expect 2 'cannot open' "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/none.json"
echo '{"width": 960, "height": 720, "fx": 800}' > "$tmp/badcal.json"
expect 2 'badcal.json: fy: missing' "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/badcal.json"
one_line_error "$PB" track --camera "$tmp/clip.mp4" --calibration "$tmp/badcal.json"
expect 2 "family 'tag16h5' is refused" "$PB" track --family tag16h5 "$tmp/f10.png"
expect 2 "tracker: must be 'truth' or 'camera'" "$PB" deliver --object disk --method dipole --tracker sonar
sed 's/"marker_id": 2/"marker_id": 0/' "$ASSETS/scenes/fig10.json" > "$tmp/dup_ids.json"
expect 2 'goal.marker_id: must differ from robot.marker_id' "$PB" deliver --scene "$tmp/dup_ids.json" --object disk --method dipole --tracker camera
sed 's/"latency": 0.030}/"latency": 0.030, "give_up_after": -1}/' "$ASSETS/scenes/fig10.json" > "$tmp/giveup.json"
expect 2 'giveup.json: tracking.give_up_after: must be in \(0, 3600\] s' "$PB" deliver --scene "$tmp/giveup.json" --object disk --method dipole --tracker camera
sed 's/"latency": 0.030}/"latency": 0.030, "noise_stream": -2}/' "$ASSETS/scenes/fig10.json" > "$tmp/stream.json"
expect 2 'stream.json: tracking.noise_stream: must be an integer in \[0, 1000000000\], got -2' "$PB" experiment table --scene "$tmp/stream.json" --methods dipole --out "$tmp/never"
sed 's/"id": 1,/"id": 0,/' "$ASSETS/objects/disk.json" > "$tmp/disk0.json"
expect 2 'marker IDs must all differ' "$PB" deliver --scene fig10 --object "$tmp/disk0.json" --method dipole --tracker camera

# Images the detector cannot take are refused before decoding (libapriltag crashes under 3 px).
IMG="$DATA/images"
expect 2 '1x1.png: image is 1x1 px; at least 8 px each side needed' "$PB" track "$IMG/1x1.png"
expect 2 '100x2.png: image is 100x2 px' "$PB" track "$IMG/100x2.png"
expect 2 '2x2_16bit.png: image is 2x2 px' "$PB" track --json "$IMG/2x2_16bit.png"
expect 2 'declares_20000x20000.png: image is 20000x20000 px; at most 16384 px a side' timeout 60 "$PB" track "$IMG/declares_20000x20000.png"
expect 2 '100x2.avi: frame is 100x2 px' timeout 60 "$PB" track --camera "$IMG/100x2.avi"
for f in 1x1.png 100x2.png declares_20000x20000.png; do one_line_error timeout 60 "$PB" track "$IMG/$f"; done

finish
