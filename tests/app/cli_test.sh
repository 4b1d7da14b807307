#!/usr/bin/env bash
# CLI contract: exit 0 success, 1 job failed, 2 bad input; one clear line per error on stderr.
source "$(dirname "$0")/cli_lib.sh" "$@"

expect 0 'ok +.*L-shape' "$PB" check "$ASSETS"/objects/*.json "$ASSETS"/scenes/*.json
expect 2 'self-intersecting' "$PB" check "$DATA/broken/self_intersecting.json"
expect 2 'clockwise' "$PB" check "$DATA/broken/clockwise.json"
expect 2 'marker: marker off the object' "$PB" check "$DATA/broken/marker_off.json"
expect 2 'mass: must be in \[0.01, 20\] kg, got -0.2' "$PB" check "$DATA/broken/negative_mass.json"
expect 2 'colour: unknown key' "$PB" check "$DATA/broken/unknown_key.json"
expect 2 'invalid JSON at line 3' "$PB" check "$DATA/broken/truncated.json"
expect 2 'cannot open' "$PB" check "$tmp/missing.json"
expect 2 '"valid": false' "$PB" check --json "$DATA/broken/clockwise.json" "$ASSETS/objects/box.json"
# valid files still reported ok next to a broken one
expect 2 'ok +.*box' "$PB" check "$DATA/broken/clockwise.json" "$ASSETS/objects/box.json"

# push: a centred push of the box moves it about forward - gap (0.3 - 0.15 m) along +x
"$PB" push --object box --forward 0.3 --seed 3 >"$tmp/push" 2>/dev/null
if [ $? -eq 0 ] && awk -F, 'NR==4 && NF==7 && $5 > 0.14 && $5 < 0.16 && ($6 < 0.005 && $6 > -0.005) {ok=1} END {exit !ok}' "$tmp/push"; then
  passes=$((passes + 1))
else
  echo "FAIL: push sample line"; cat "$tmp/push"; fails=$((fails + 1))
fi
expect 0 '"sample"' "$PB" push --object L-shape --spin 10 --forward 0.1 --json
expect 0 'px,py,rx,ry,sx,sy,dtheta' "$PB" push --object disk --robot-at=-0.2,0.02 --forward 0.05
expect 0 'Usage' "$PB" push --help
expect 2 'unknown object .no-such' "$PB" push --object no-such --forward 0.1
expect 2 'forward' "$PB" push --object box --forward abc
expect 2 'robot-at' "$PB" push --object box --robot-at 1 --forward 0.1
expect 2 'overlaps the object' "$PB" push --object box --robot-at=-0.11,0 --forward 0.1
expect 2 'outside the table' "$PB" push --object box --robot-at=5,0 --forward 0.1
expect 2 'no start' "$PB" push --scene fig10 --start Z --object box --forward 0.1
expect 2 'subcommand' "$PB"
one_line_error "$PB" push --object no-such --forward 0.1
one_line_error "$PB" push --object box --forward abc
one_line_error "$PB" push --object "$DATA/broken/truncated.json" --forward 0.1
one_line_error "$PB" push --scene "$tmp/nope.json" --object box --forward 0.1

# collect / deliver / experiment
expect 0 'wrote .*150 samples' "$PB" collect --object disk --samples 150 --out "$tmp/disk.csv" --no-sync --seed 2
expect 0 'SUCCESS: learned' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1
expect 0 'SUCCESS: dipole' "$PB" deliver --object disk --method dipole --goal=0.3,0.1
# among obstacles the default method plans: the disk through the corridor's gap (deterministic)
expect 0 'SUCCESS: planned' "$PB" deliver --scene corridor --start C --object disk --strategy "$tmp/disk.csv" --time-limit 1200
expect 0 '"replans": [0-9]+' "$PB" deliver --scene corridor --start A --object disk --strategy "$tmp/disk.csv" --time-limit 1200 --json
# among obstacles the default limit follows the way (480 s per 0.8 m, at least 480 s); --time-limit wins
expect 0 'time limit [0-9]+ s \(480 s per 0.8 m of the way, at least 480 s\); the planned way from where the object lies is [0-9.]+ m' "$PB" deliver --scene corridor --start C --object disk --strategy "$tmp/disk.csv"
expect 0 'time limit 1200 s \(asked\)' "$PB" deliver --scene corridor --start C --object disk --strategy "$tmp/disk.csv" --time-limit 1200
"$PB" deliver --scene corridor --start C --object disk --strategy "$tmp/disk.csv" --json >"$tmp/way.json" 2>/dev/null
if python3 -c "import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if d['way'] > 0.8 and abs(d['time_limit'] - max(480, 600 * d['way'])) < 1e-6 else 1)" "$tmp/way.json"; then passes=$((passes + 1))
else echo "FAIL: deliver's time limit among obstacles must be max(480, 600 s/m x the way)"; fails=$((fails + 1)); fi
expect 0 '"outcome": "success"' "$PB" deliver --object disk --method dipole --goal=0.3,0.1 --json
# One rule for a goal: on a grid of goals in three scenes, plan refuses exactly the goals deliver
# refuses (exit 2 before it runs, with plan's words) and admits the ones deliver runs.
if python3 - "$PB" "$tmp/disk.csv" <<'PY'
import json, subprocess, sys
pb, strategy = sys.argv[1], sys.argv[2]
sizes = {"clutter": (2.4, 1.8), "corridor": (1.8, 1.3), "fig10": (1.8, 1.3)}
bad, seen = [], {"admitted": 0, "refused": 0}
for scene, (w, h) in sizes.items():
    for i in range(7):  # the outer goals 2 % of the table inside its edge, where the disk has no room
        for j in range(5):
            g = f"{0.96 * w * (i / 6 - 0.5):.3f},{0.96 * h * (j / 4 - 0.5):.3f}"
            p = subprocess.run([pb, "plan", "--scene", scene, "--object", "disk", "--goal=" + g, "--json"],
                               capture_output=True, text=True)
            plan = json.loads(p.stdout)
            d = subprocess.run([pb, "deliver", "--scene", scene, "--object", "disk", "--strategy", strategy,
                                "--goal=" + g, "--time-limit", "1"], capture_output=True, text=True)
            if plan["admitted"]:
                seen["admitted"] += 1
                if d.returncode not in (0, 1): bad.append((scene, g, "admitted by plan, deliver exit %d: %s" % (d.returncode, d.stderr.strip())))
            else:
                seen["refused"] += 1
                # the words name where the object lies, as plan and deliver each have it (the
                # tracker's pose, to a millimetre): no way is compared up to the first "from".
                words = plan["why"] if plan["verdict"] != "no_way" else plan["why"].split(" from ")[0]
                if d.returncode != 2 or ("--goal: " + words) not in d.stderr:
                    bad.append((scene, g, "refused by plan (%s), deliver exit %d: %s" % (plan["why"], d.returncode, d.stderr.strip())))
print(seen)
for b in bad: print("  mismatch", *b)
sys.exit(1 if bad or min(seen.values()) < 5 else 0)
PY
then passes=$((passes + 1)); else echo "FAIL: plan and deliver must answer every goal of the grid by the one rule"; fails=$((fails + 1)); fi
# --perturb: the simulated object changed after learning, logged (a 1 s run times
# out: exit 1); bad parts refused
expect 0 'perturb disk: ground friction 0.[0-9]+ -> 0.[0-9]+; contact friction' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1 --perturb ground=0.7,contact=2
expect 1 'centre of mass moved 1[0-9].[0-9] mm towards 90 deg' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1 --perturb com=0.015@90 --time-limit 1
expect 2 "perturb: unknown key 'mass'" "$PB" deliver --object disk --strategy "$tmp/disk.csv" --perturb mass=2
expect 2 'perturb: ground: the factor must be in \[0.05, 20\]' "$PB" deliver --object disk --method dipole --perturb ground=100
expect 2 'disk: the centre of mass cannot move 100 mm towards 0 deg' "$PB" deliver --object disk --method dipole --perturb com=0.1@0
expect 2 'perturb: give ground=, contact= or com=' "$PB" deliver --object disk --method dipole --perturb ''
expect 2 "perturb: contact: 'x' is not a number" "$PB" experiment table --perturb contact=x --strategies "$tmp/never" --out "$tmp/p"
[ ! -e "$tmp/never" ] && passes=$((passes + 1)) || { echo "FAIL: a bad --perturb must fail before collecting"; fails=$((fails + 1)); }
expect 2 'samples' "$PB" collect --object disk --samples 0 --out "$tmp/x.csv"
expect 2 'x.csv: cannot write' "$PB" collect --object disk --samples 5 --out /proc/nope/x.csv
expect 2 'cannot open strategy' "$PB" deliver --object disk --strategy "$tmp/none.csv"
expect 2 'nan.csv:4:.*not finite' "$PB" deliver --object disk --strategy "$DATA/strategies/nan.csv"
expect 2 'wrong_version.csv:1:1: unsupported' "$PB" deliver --object disk --strategy "$DATA/strategies/wrong_version.csv"
expect 2 "method: must be 'auto', 'learned', 'planned' or 'dipole'" "$PB" deliver --object disk --method magic
expect 2 'strategy: required' "$PB" deliver --object disk
expect 2 'goal: the goal \(3.000, 0.000\) is off the table \(x in \[-0.90, 0.90\] m' "$PB" deliver --object disk --method dipole --goal=3,0
expect 2 'offset: must be in \[0, 0.5\] m \(0 = the 90th percentile' "$PB" deliver --object disk --method dipole --offset=-1
# Goals with tolerances: each bad value exits 2 naming its flag.
expect 2 '--tolerance: must be in \(0, 1\] m' "$PB" deliver --object disk --method dipole --tolerance=-0.01,5
expect 2 '--tolerance: must be in \(0, 180\] degrees' "$PB" deliver --object disk --method dipole --tolerance=0.01,nan
expect 2 "--tolerance: expected 'POS_M,ANGLE_DEG'" "$PB" deliver --object disk --method dipole --tolerance=0.01
expect 2 "--tolerance: expected 'POS_M,ANGLE_DEG'" "$PB" deliver --object disk --method dipole --tolerance=0.01,2,3
expect 2 '--coverage: must be in \(0, 1\]' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1,20 --coverage 0
expect 2 '--coverage: must be in \(0, 1\]' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1,20 --coverage 1.5
expect 2 '--coverage: must be in \(0, 1\]' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1,20 --coverage nan
expect 2 '--coverage: needs a goal heading' "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1 --coverage 0.95
one_line_error "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1 --coverage 0.95
# A placement of the L-shape from the default start to coverage 0.95 (the judge's, on the
# tracked pose at the end); and one asked for all of it, which noise never gives, fails in its
# time with its best coverage said.
"$PB" collect --object L-shape --out "$tmp/L.csv" --seed 1 > /dev/null 2>&1
expect 0 'coverage 0.9[5-9][0-9] at the end' "$PB" deliver --object L-shape --strategy "$tmp/L.csv" --goal=0.25,0.1,45 --coverage 0.95
"$PB" deliver --object L-shape --strategy "$tmp/L.csv" --goal=0.25,0.1,45 --coverage 0.95 --json > "$tmp/place.json" 2> /dev/null
if python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); p=j["final_pose"]; assert j["success"] and j["coverage"] >= 0.95 and j["best_coverage"] >= j["coverage"] and len(p) == 3 and abs(p[0]-0.25) < 0.02 and abs(p[1]-0.1) < 0.02 and abs(p[2]-45) < 3 and 0 < j["time_to_paper"] <= j["time_to_tolerance"] <= j["time"]' "$tmp/place.json"; then
  passes=$((passes + 1))
else
  echo "FAIL: the placement's JSON (coverage, final_pose, times)"; cat "$tmp/place.json" | head -30; fails=$((fails + 1))
fi
expect 1 'coverage 0\.[0-9]+ at the end, 0\.9[0-9]+ at best \(asked 1.000\)' "$PB" deliver --object L-shape --strategy "$tmp/L.csv" --goal=0.25,0.1,45 --coverage 1 --time-limit 200
expect 2 'shard' "$PB" experiment table --shard 2/2 --strategies "$tmp/s" --out "$tmp/t"

# fidelity: the canonical pushes against the quasi-static oracle; exit 0 = bounds met
expect 0 '"sticking_within_5_percent": 2[0-9]' "$PB" fidelity --json
expect 0 'box y=\+0 cm, towards \+y \| 5[0-9].[0-9] \| 5[0-9].[0-9]' "$PB" fidelity --objects box --out "$tmp/fid"
expect 0 'motion cone' cat "$tmp/fid.md"
expect 2 'distance: must be in' "$PB" fidelity --distance 1
expect 2 'speed: must be in' "$PB" fidelity --speed 0
expect 2 'unknown object|cannot open' "$PB" fidelity --objects nothing
expect 0 'wrote .*p.json \(6 paths' "$PB" fidelity --objects L-shape,scissors --paths "$tmp/p.json"
expect 0 'wrote .*pushes.png' "$PB" figure pushes --paths "$tmp/p.json" --out "$tmp/pushes.png" --dpi 50
expect 2 'fid.md: not JSON' "$PB" figure pushes --paths "$tmp/fid.md"
expect 2 'path-distance: must be in' "$PB" fidelity --path-distance 1 --paths "$tmp/q.json"
# At 60 steps per second the off-centre disk turns 8 % too fast: a bound missed is exit 1.
expect 1 '[0-9]+ of 22;.*at 60 steps per s' "$PB" fidelity --rate 60
expect 2 'rate: must be in .* whole multiple of .*30 Hz' "$PB" fidelity --rate 100

# plan: the object's way among obstacles (exit 1 when there is none)
expect 0 'admitted: [0-9]+ poses' "$PB" plan --scene corridor --object L-shape --start C
expect 0 '"status": "found"' "$PB" plan --scene narrow --object snake-shape --start A --json
expect 1 'refused \(no_room\): .*the object does not fit at the goal at any of 16 headings with 20 mm clear of the walls, boxes and the table' "$PB" plan --scene corridor --object L-shape --start C --goal=0.05,0.5
# the planner's own flags give its status, the clearance named too
expect 1 'goal_blocked: the object does not fit at the goal at any of 16 headings with 20 mm clear of the walls' "$PB" plan --scene corridor --object L-shape --start C --goal=0.05,0.5 --iterations 1000
expect 1 'start_blocked' "$PB" plan --scene corridor --object L-shape --from=0.0,0.5,0 --ramp 0
expect 2 'from: expected x,y,theta_deg' "$PB" plan --scene corridor --object L-shape --from=1,2
expect 2 'spin-clearance: must be in \[0, 0.5\] m' "$PB" plan --scene corridor --object L-shape --spin-clearance nan
# l-turn's way exists with the spin clearance; corridor's gap is too narrow for the L-shape's
# bounding circle (it passes only at some headings), so asked for there it is no way.
expect 0 '"status": "found"' "$PB" plan --scene l-turn --object L-shape --spin-clearance 0.06 --json
expect 1 'no_path' "$PB" plan --scene corridor --object L-shape --spin-clearance 0.06 --iterations 5000
# ... but it is with the tight one, which a planned delivery asks next
expect 0 '"status": "found"' "$PB" plan --scene corridor --object L-shape --spin-clearance 0.01 --json
expect 2 'from and --start: give one' "$PB" plan --scene corridor --object L-shape --start A --from=0,0,0
expect 2 'clearance: must be in \[0, 0.5\] m' "$PB" plan --scene corridor --object L-shape --clearance 2
expect 2 'iterations: must be in' "$PB" plan --scene corridor --object L-shape --iterations 0
expect 2 'goal: lies outside the table' "$PB" plan --scene corridor --object L-shape --goal=5,0
expect 2 'no start' "$PB" plan --scene corridor --object L-shape --start Z
one_line_error "$PB" plan --scene corridor --object L-shape --from=nan,0,0
# experiment obstacles: a goal with no room for an object, and unknown methods, are bad input
cat >"$tmp/tight.json" <<'JSON'
{"name": "tight", "table": {"size": [1.8, 1.3]},
 "goal": {"marker_id": 2, "at": [0.5, 0.0]},
 "obstacles": [[[0.55, -0.3], [0.6, -0.3], [0.6, 0.3], [0.55, 0.3]]],
 "start": {"object": {"at": [-0.3, 0.0], "angle": 0.0}, "robot": [-0.6, 0.0]},
 "starts": {"A": {"object": {"at": [-0.3, 0.0], "angle": 0.0}, "robot": [-0.6, 0.0]}}}
JSON
expect 2 "scene tight: the goal \(0.500, 0.000\) leaves no room for 'L-shape'" "$PB" experiment obstacles --scenes "$tmp/tight.json" --objects L-shape --starts A --trials 1 --samples 20 --strategies "$tmp/os" --out "$tmp/o"
expect 2 "scene corridor: the goal \\(0.050, 0.500\\) leaves no room for 'L-shape'" "$PB" deliver --scene corridor --start C --object L-shape --strategy "$tmp/disk.csv" --goal=0.05,0.5
# a small sweep: one scene, one object, one start, planned only; its table and its figure
expect 0 '### corridor' "$PB" experiment obstacles --scenes corridor --objects L-shape --starts C --trials 1 --methods planned --samples 150 --tracks --strategies "$tmp/os" --out "$tmp/ob"
expect 0 '"planned_path"' cat "$tmp/ob.json"
expect 0 'wrote .*ob.png' "$PB" figure trajectories --trials "$tmp/ob.json" --out "$tmp/ob.png"
# the operator's goals as a sweep: goals over the whole table, the refused ones counted by reason
# and drawn on the layout; bad --goals exit 2 naming the flag
expect 0 '### Goals drawn over the table' "$PB" experiment obstacles --scenes clutter --objects L-shape --starts A --goals random:12 --methods planned --samples 150 --strategies "$tmp/os" --time-limit 20 --out "$tmp/rg"
if python3 -c "import json,sys; t=json.load(open(sys.argv[1]))['trials']; r=[x for x in t if x.get('refused')]; sys.exit(0 if len(t) == 12 and 0 < len(r) < 12 and all(x['why'] and not x['success'] for x in r) and sum(1 for x in t if 'goal_heading' in x) == 6 else 1)" "$tmp/rg.json"; then passes=$((passes + 1))
else echo "FAIL: --goals random:12 must draw 12 goals, 6 with a heading, some refused with their words"; fails=$((fails + 1)); fi
expect 0 '\| clutter \| 12 \| [0-9]+ \|' cat "$tmp/rg.md"
expect 0 'wrote .*rg.png' "$PB" figure layout --scene clutter --results "$tmp/rg.json" --out "$tmp/rg.png"
expect 2 'results: .*no trial on scene corridor' "$PB" figure layout --scene corridor --results "$tmp/rg.json" --out "$tmp/rg2.png"
expect 2 'goals: expected random:N with N in \[1, 1000\]' "$PB" experiment obstacles --goals random:0 --strategies "$tmp/os" --out "$tmp/o"
expect 2 'goals: random:N gives each cell N goals of one trial each; leave out --trials' "$PB" experiment obstacles --goals random:3 --trials 2 --strategies "$tmp/os" --out "$tmp/o"
expect 2 "methods: 'planned', 'learned' or 'dipole', got 'magic'" "$PB" experiment obstacles --methods magic --objects L-shape --starts A --trials 1 --samples 20 --strategies "$tmp/os" --out "$tmp/o"
expect 2 'offset: must be in \[0, 0.5\] m' "$PB" experiment table --offset=-0.01 --strategies "$tmp/s" --out "$tmp/t"
expect 2 'cannot open' "$PB" experiment merge --out "$tmp/m" "$tmp/missing.json"
echo '{"kind": "table", "trials": [{"object": 3}]}' > "$tmp/bad.json"
expect 2 'bad.json: trials\[0\]' "$PB" experiment merge --out "$tmp/m" "$tmp/bad.json"
one_line_error "$PB" deliver --object disk --strategy "$DATA/strategies/not_a_number.csv"
# a shard run and its merge give a table
# a strategy collected at another physics rate (those without the key were collected at 240 Hz) is
# collected again, one at the scene's rate reused
small=(experiment table --objects disk --starts F --trials 1 --methods learned --samples 10 --strategies "$tmp/sr" --out "$tmp/sr")
expect 0 'collected .*sr/disk.csv' "$PB" "${small[@]}"
expect 0 '# physics_rate=120' cat "$tmp/sr/disk.csv"
expect 0 'reusing .*sr/disk.csv' "$PB" "${small[@]}"
sed -i 's/^# physics_rate=.*/# physics_rate=240/' "$tmp/sr/disk.csv"
expect 0 'disk.csv was collected with the physics at 240 Hz, the scene runs 120 Hz: collecting again' "$PB" "${small[@]}"
expect 0 'wrote .*t0.json' "$PB" experiment table --objects disk --starts F --trials 2 --methods dipole --shard 0/2 --strategies "$tmp/s" --out "$tmp/t0"
expect 0 'wrote .*t1.json' "$PB" experiment table --objects disk --starts F --trials 2 --methods dipole --shard 1/2 --strategies "$tmp/s" --out "$tmp/t1"
expect 0 '\| F \| [0-9]+ \|$' "$PB" experiment merge --out "$tmp/m" "$tmp/t0.json" "$tmp/t1.json"
if grep -c '"method": "dipole"' "$tmp/m.json" | grep -qx 2; then passes=$((passes + 1)); else echo "FAIL: merge kept $(grep -c dipole "$tmp/m.json") trials"; fails=$((fails + 1)); fi
# placement: random starts to random goal poses; two shards merged give the whole run's bytes
# (headings and final poses read back and written again), and the figure draws both images
pl=(experiment placement --objects disk,L-shape --trials 3 --time-limit 120 --strategies "$tmp/s")
expect 0 'wrote .*plw.json \(6 trials\)' "$PB" "${pl[@]}" --out "$tmp/plw"
expect 0 '^\| all \| 6 \| [0-9]+ \| [0-9]+ \| 0\.[0-9]{3} \|' cat "$tmp/plw.md"
expect 0 'pushbench experiment placement --scene fig10 --seed 1 --shard 0/1 --trials 3 --coverage 0.95 --time-limit 120' cat "$tmp/plw.md"
"$PB" "${pl[@]}" --shard 0/2 --out "$tmp/pl0" > /dev/null 2>&1
"$PB" "${pl[@]}" --shard 1/2 --out "$tmp/pl1" > /dev/null 2>&1
expect 0 'wrote .*plm.json \(6 trials\)' "$PB" experiment merge --out "$tmp/plm" "$tmp/pl0.json" "$tmp/pl1.json"
# (the merge writes the trials in the order one process runs them: the same bytes, both files)
if cmp -s "$tmp/plw.json" "$tmp/plm.json" && cmp -s "$tmp/plw.md" "$tmp/plm.md"; then
  passes=$((passes + 1))
else echo "FAIL: the merged placement shards differ from the whole run"; fails=$((fails + 1)); fi
# shards missing, given twice or of another sweep are refused, naming them
expect 2 'shard 1/2 missing' "$PB" experiment merge --out "$tmp/plx" "$tmp/pl0.json"
expect 2 'shard 0/2 given twice: .*pl0.json and .*pl0b.json' sh -c "cp '$tmp/pl0.json' '$tmp/pl0b.json' && '$PB' experiment merge --out '$tmp/plx' '$tmp/pl0.json' '$tmp/pl0b.json' '$tmp/pl1.json'"
"$PB" "${pl[@]}" --shard 1/2 --k 7 --out "$tmp/pl1k" > /dev/null 2>&1
expect 2 'pl1k.json: another sweep than .*pl0.json \(k differ\)' "$PB" experiment merge --out "$tmp/plx" "$tmp/pl0.json" "$tmp/pl1k.json"
no_file "$tmp/plx.json"
expect 0 'wrote .*fp-worst.png' "$PB" figure placement --results "$tmp/plw.json" --out "$tmp/fp.png"
check_file "$tmp/fp.png"
expect 2 "a 'table' result, not 'placement'" "$PB" figure placement --results "$tmp/m.json"
expect 2 '--coverage: must be in \(0, 1\]' "$PB" experiment placement --coverage 0 --strategies "$tmp/never" --out "$tmp/p"
# goals beside the edge: the command line keeps the family; an unknown one is refused naming it
expect 0 'wrote .*ple.json \(6 trials\)' "$PB" "${pl[@]}" --goals edge --out "$tmp/ple"
expect 0 'time-limit 120 --samples 400 --goals edge -->' cat "$tmp/ple.md"
expect 2 "--goals: 'anywhere' or 'edge', got 'side'" "$PB" "${pl[@]}" --goals side --out "$tmp/plx"
expect 2 '--time-limit: must be in \(0, 86400\] s' "$PB" experiment placement --time-limit -1 --strategies "$tmp/never" --out "$tmp/p"
expect 2 "--collection: 'random' or 'active'" "$PB" experiment placement --collection mixed --strategies "$tmp/never" --out "$tmp/p"
# the active strategies stand in for the random ones, and the command line says so
expect 0 '--collection active --active-samples 12' "$PB" experiment placement --objects disk --trials 1 --time-limit 60 --collection active --active-samples 12 --strategies "$tmp/s" --out "$tmp/pa"
expect 0 '^# collection=active' cat "$tmp/s/disk-active.csv"
# the strategy on its own object changed after learning, frozen and adapting
expect 0 '\| disk-perturbed \| disk \| [0-9]+ \|' "$PB" experiment transfer --objects disk --starts F --deliveries 20 --perturb contact=0.5 --strategies "$tmp/s" --out "$tmp/tp"
expect 0 '"perturb": "contact=0.5"' cat "$tmp/tp.json"

# --- rendering: videos, frames, figures, demo ---
expect 0 'wrote .*d.mp4 \([0-9]+ frames\)' "$PB" deliver --object disk --method dipole --goal=0.1,0.0 --time-limit 20 --video "$tmp/v/d.mp4" --frames "$tmp/frames" --speed 4 --width 320 --height 180
check_file "$tmp/v/d.mp4"
check_file "$tmp/frames/frame_000000.png"
no_file "$tmp/v/.d.part.mp4"
expect 2 'must end in .mp4 or .avi' "$PB" deliver --object disk --method dipole --video "$tmp/x.mkv"
expect 2 "codec 'ZZZZ' cannot be opened" "$PB" deliver --object disk --method dipole --video "$tmp/z.mp4" --codec ZZZZ
one_line_error "$PB" deliver --object disk --method dipole --video "$tmp/z.mp4" --codec ZZZZ
no_file "$tmp/z.mp4" "$tmp/.z.part.mp4"
expect 2 'not writable|cannot create' "$PB" deliver --object disk --method dipole --video /proc/nope/x.mp4
expect 2 "GL backend must be 'osmesa' or 'egl'" "$PB" deliver --object disk --method dipole --video "$tmp/g.mp4" --gl vulkan
expect 2 'speed: must be positive' "$PB" deliver --object disk --method dipole --video "$tmp/s.mp4" --speed 0
# figures and their bad input
expect 0 'wrote .*f7.png \(1200 x 1000 px, 200 dpi\)' "$PB" figure strategy --strategy "$tmp/s/disk.csv" --out "$tmp/f7.png"
check_file "$tmp/f7.png"
expect 0 'wrote .*f7.svg' "$PB" figure strategy --strategy "$tmp/s/disk.csv" --object disk --out "$tmp/f7.svg" --width 4 --height 3 --dpi 100
if grep -q '<svg' "$tmp/f7.svg" && grep -q 'samples' "$tmp/f7.svg"; then passes=$((passes + 1)); else echo "FAIL: f7.svg is not an SVG with a caption"; fails=$((fails + 1)); fi
expect 2 'cannot open strategy' "$PB" figure strategy --strategy "$tmp/none.csv"
expect 2 'nan.csv:4:.*not finite' "$PB" figure strategy --strategy "$DATA/strategies/nan.csv" --object disk
expect 2 'unknown object|no such|cannot open' "$PB" figure strategy --strategy "$tmp/s/disk.csv" --object no-such-object
expect 2 'must end in .png or .svg' "$PB" figure strategy --strategy "$tmp/s/disk.csv" --out "$tmp/f7.gif"
expect 2 'cannot write|Permission|not writable|cannot create' "$PB" figure layout --out /proc/nope/f10.png
expect 2 'dpi: must be within' "$PB" figure layout --dpi 5 --out "$tmp/f10.png"
expect 0 'wrote .*f10.png' "$PB" figure layout --scene fig10 --out "$tmp/f10.png"
expect 0 'wrote .*f11.png' "$PB" figure table --results "$tmp/m.json" --out "$tmp/f11.png"
check_file "$tmp/f11.md"
expect 2 "a 'table' result, not 'learning'" "$PB" figure learning --results "$tmp/m.json" --out "$tmp/f9.png"
# experiment headings and its figure: the same trials with and without a heading, then how the
# heading error falls.
mkdir -p "$tmp/hs" && cp "$tmp/disk.csv" "$tmp/hs/disk.csv"
expect 0 '\| disk \| 100 \| 100 \| 100 \|' "$PB" experiment headings --objects disk --starts A --trials 2 --strategies "$tmp/hs" --out "$tmp/hd"
expect 0 'wrote .*fh.png' "$PB" figure headings --results "$tmp/hd.json" --out "$tmp/fh.png"
# tolerances in sweeps: a coverage judges the goals with a heading (their results carry it), a
# position tolerance every goal; both are in the command line, and bad ones exit 2 naming the flag
expect 0 'pushbench experiment headings .* --coverage 0.9 -->' "$PB" experiment headings --objects disk --starts A --trials 2 --coverage 0.9 --strategies "$tmp/hs" --out "$tmp/hc"
if python3 -c 'import json, sys
t = json.load(open(sys.argv[1]))["trials"]
pose = [x for x in t if x["method"] == "pose"]
ok = len(pose) == 2 and all(x["success"] == (x["coverage"] >= 0.9) for x in pose)
ok = ok and all("coverage" not in x for x in t if x["method"] == "learned")
sys.exit(not ok)' "$tmp/hc.json"; then passes=$((passes + 1)); else echo "FAIL: headings --coverage did not judge its pose trials by coverage"; fails=$((fails + 1)); fi
expect 0 'pushbench experiment table .* --tolerance 0.008,10' "$PB" experiment table --objects disk --starts F --trials 2 --methods dipole --tolerance 0.008,10 --strategies "$tmp/s" --out "$tmp/tt"
if python3 -c 'import json, sys
t = json.load(open(sys.argv[1]))["trials"]
sys.exit(not (len(t) == 2 and all(x["final_error"] < 0.008 for x in t if x["success"]) and any(x["success"] for x in t)))' "$tmp/tt.json"; then passes=$((passes + 1)); else echo "FAIL: table --tolerance 0.008 did not judge its goals within 8 mm"; fails=$((fails + 1)); fi
expect 2 "--tolerance: expected 'POS_M,ANGLE_DEG'" "$PB" experiment table --tolerance 0.01 --strategies "$tmp/never" --out "$tmp/x"
expect 2 '--tolerance: must be in \(0, 1\] m' "$PB" experiment placement --tolerance=-1,10 --strategies "$tmp/never" --out "$tmp/x"
expect 2 '--coverage: must be in \(0, 1\]' "$PB" experiment headings --coverage 1.5 --strategies "$tmp/never" --out "$tmp/x"
expect 2 "a 'table' result, not 'headings'" "$PB" figure headings --results "$tmp/m.json" --out "$tmp/fh.png"
expect 2 'no trial has tracks' "$PB" figure trajectories --trials "$tmp/m.json" --out "$tmp/f8.png"
expect 2 'bad.json: trials\[0\]' "$PB" figure table --results "$tmp/bad.json"
expect 2 'invalid JSON' "$PB" figure table --results "$DATA/broken/truncated.json"
expect 0 'wrote .*tr.json' "$PB" experiment table --objects disk --starts F --trials 1 --methods dipole --tracks --video "$tmp/tv" --strategies "$tmp/s" --out "$tmp/tr"
check_file "$tmp/tv/disk-F-dipole-t0.mp4"
expect 0 'wrote .*f8.png' "$PB" figure trajectories --trials "$tmp/tr.json" --select method=dipole --out "$tmp/f8.png"
expect 2 'no trial with tracks matches' "$PB" figure trajectories --trials "$tmp/tr.json" --select method=learned --out "$tmp/f8.png"
expect 2 "unknown key 'colour'" "$PB" figure trajectories --trials "$tmp/tr.json" --select colour=red --out "$tmp/f8.png"
# an interrupted sweep resumes from its journal and gives the very results of an uninterrupted one
sweep=(experiment table --objects disk --starts F B --trials 4 --methods dipole --threads 1 --tracker camera --strategies "$tmp/s")
"$PB" "${sweep[@]}" --out "$tmp/whole" >/dev/null 2>&1
"$PB" "${sweep[@]}" --out "$tmp/cut" >/dev/null 2>&1 & cut_pid=$!
# wait for a state, not a time: two trials journaled (or the sweep gone, which the check reports)
while kill -0 $cut_pid 2>/dev/null; do [ -f "$tmp/cut.partial.jsonl" ] && [ "$(wc -l < "$tmp/cut.partial.jsonl")" -ge 3 ] && break; sleep 0.02; done
kill -9 $cut_pid 2>/dev/null; wait $cut_pid 2>/dev/null
if [ -f "$tmp/cut.partial.jsonl" ] && [ ! -f "$tmp/cut.json" ]; then
  passes=$((passes + 1))
  expect 2 'cut.partial.jsonl: an interrupted run of this sweep left its trials here; --resume continues it' "$PB" "${sweep[@]}" --out "$tmp/cut"
  expect 2 'cut.partial.jsonl: was started with other options' "$PB" "${sweep[@]}" --out "$tmp/cut" --seed 2 --resume
  # the same options over an edited scene file are other trials too
  sed 's/"latency": 0.030}/"latency": 0.030, "noise_stream": 1}/' "$ASSETS/scenes/fig10.json" > "$tmp/scene-copy.json"
  sed "1s|\"scene\":\"fig10\"|\"scene\":\"$tmp/scene-copy.json\"|" "$tmp/cut.partial.jsonl" > "$tmp/sc.partial.jsonl"
  grep -q "\"scene\":\"$tmp/scene-copy.json\"" "$tmp/sc.partial.jsonl" || { echo "FAIL: journal head not rewritten"; fails=$((fails + 1)); }
  expect 2 'sc.partial.jsonl: was started with other options' "$PB" "${sweep[@]}" --scene "$tmp/scene-copy.json" --out "$tmp/sc" --resume
  cp "$ASSETS/scenes/fig10.json" "$tmp/scene-copy.json"  # the scene as it was: the journal is taken up
  expect 0 'wrote .*sc.json \(8 trials\)' "$PB" "${sweep[@]}" --scene "$tmp/scene-copy.json" --out "$tmp/sc" --resume
  # (all but the lines naming the scene: its path, and the command line that gives it)
  if cmp -s <(grep -v -e '"scene":' -e '"command":' "$tmp/whole.json") <(grep -v -e '"scene":' -e '"command":' "$tmp/sc.json"); then passes=$((passes + 1));
  else echo "FAIL: the sweep resumed over the scene's copy differs from the uninterrupted one"; fails=$((fails + 1)); fi
  { head -1 "$tmp/cut.partial.jsonl"; echo '{"object": "disk",'; tail -n +2 "$tmp/cut.partial.jsonl"; } > "$tmp/mid.partial.jsonl"
  expect 2 'mid.partial.jsonl:2: invalid JSON' "$PB" "${sweep[@]}" --out "$tmp/mid" --resume
  printf '{"object": "di' >> "$tmp/cut.partial.jsonl"  # a crash in the middle of a write
  expect 0 'dropping a half-written last line' "$PB" "${sweep[@]}" --out "$tmp/cut" --resume
  if cmp -s "$tmp/whole.json" "$tmp/cut.json" && [ ! -f "$tmp/cut.partial.jsonl" ]; then passes=$((passes + 1));
  else echo "FAIL: the resumed sweep differs from the uninterrupted one, or left its journal"; fails=$((fails + 1)); fi
else
  echo "FAIL: the sweep could not be interrupted (it ended first, or wrote no journal)"; fails=$((fails + 1))
fi
echo '{"sweep": 1}' > "$tmp/bad.partial.jsonl"
expect 2 'bad.partial.jsonl: was started with other options' "$PB" "${sweep[@]}" --out "$tmp/bad" --resume
echo 'not json' > "$tmp/bad.partial.jsonl"
expect 2 'bad.partial.jsonl:1: not a sweep journal' "$PB" "${sweep[@]}" --out "$tmp/bad" --resume

# the main job, on a small strategy so that it stays quick
expect 0 'deliveries succeeded' "$PB" demo --object disk --samples 60 --strategies "$tmp/ds" --out "$tmp/demo" --speed 40
for f in demo-strategy.png demo-trajectories.png demo.mp4 demo.md; do check_file "$tmp/demo/$f"; done
if grep -qE '^\| ours \| \(0.40, 0.00\) \|' "$tmp/demo/demo.md" && [ "$(grep -c '^| dipole' "$tmp/demo/demo.md")" -eq 3 ]; then
  passes=$((passes + 1)); else echo "FAIL: demo.md lacks the six runs"; sed 's/^/  | /' "$tmp/demo/demo.md"; fails=$((fails + 1)); fi

# Hardened inputs: every case one clear line and exit 2, never a signal or a hang.
sed 's/"mass": [0-9.e-]*/"mass": 1e309/' "$ASSETS/objects/disk.json" > "$tmp/huge_mass.json"
expect 2 'huge_mass.json: number out of range at line [0-9]+, column [0-9]+: .1e309.' "$PB" check "$tmp/huge_mass.json"
sed 's/"fps": [0-9.]*/"fps": -1e99999/' "$ASSETS/scenes/default.json" > "$tmp/huge_fps.json"
expect 2 'huge_fps.json: number out of range' "$PB" check "$tmp/huge_fps.json"
expect 2 'number out of range' "$PB" deliver --scene "$tmp/huge_fps.json" --object disk --method dipole
mkdir -p "$tmp/strategy_dir"
expect 2 'strategy_dir: is a directory, not a strategy file' "$PB" deliver --object disk --strategy "$tmp/strategy_dir"
expect 2 '/dev/zero: not a regular file' timeout 60 "$PB" deliver --object disk --strategy /dev/zero
expect 2 '--samples: must be in \[1, 1000000\]' "$PB" experiment table --samples 0 --objects disk --starts A --trials 1 --out "$tmp/t0"
expect 2 '--samples' "$PB" experiment table --samples -5 --objects disk --starts A --trials 1 --out "$tmp/t0"
expect 2 '--offset: must be in' "$PB" experiment table --offset nan --objects disk --starts A --trials 1 --out "$tmp/t0"
expect 2 '--width/--height: not a number' "$PB" figure layout --scene fig10 --width nan --out "$tmp/l.png"
expect 2 '--spin: must be within' timeout 60 "$PB" push --object disk --spin nan --forward 0.1
expect 2 '--spin: must be within' timeout 60 "$PB" push --object disk --spin 1e12 --forward 0.1
expect 2 '--forward: must be within' timeout 60 "$PB" push --object disk --forward inf
expect 2 '--forward: must be within' timeout 60 "$PB" push --object disk --forward 1e6
for args in "push --object disk --spin nan --forward 0.1" "deliver --object disk --strategy /dev/zero"; do
  one_line_error timeout 60 "$PB" $args
done

# What Box2D cannot run is refused by check and by the commands that simulate, with its range.
sed 's/"mass": [0-9.e-]*/"mass": 1e300/' "$ASSETS/objects/disk.json" > "$tmp/heavy.json"
expect 2 'heavy.json: mass: must be in \[0.01, 20\] kg, got 1e\+300' "$PB" check "$tmp/heavy.json"
expect 2 'heavy.json: mass: must be in' timeout 60 "$PB" push --object "$tmp/heavy.json" --forward 0.1
sed 's/"time_step": [0-9.e-]*/"time_step": 3.3333e-7/' "$ASSETS/scenes/default.json" > "$tmp/step.json"
grep -q 3.3333e-7 "$tmp/step.json" || sed 's/^{/{"physics": {"time_step": 3.3333e-7},/' "$ASSETS/scenes/default.json" > "$tmp/step.json"
expect 2 'step.json: physics.time_step: must be in \[0.0001, 0.02\] s' timeout 60 "$PB" deliver --scene "$tmp/step.json" --object disk --method dipole
sed 's/"max_speed": [0-9.e-]*/"max_speed": 1e-9/' "$ASSETS/scenes/default.json" > "$tmp/slow.json"
grep -q 1e-9 "$tmp/slow.json" || sed 's/"robot": {/"robot": {"max_speed": 1e-9, /' "$ASSETS/scenes/default.json" > "$tmp/slow.json"
expect 2 'slow.json: robot.max_speed: must be in \[0.001, 2\] m/s, got 1e-09' timeout 60 "$PB" deliver --scene "$tmp/slow.json" --object disk --method dipole
sed 's/"resolution": \[[0-9, ]*\]/"resolution": [1, 1]/' "$ASSETS/scenes/fig10.json" > "$tmp/tiny_cam.json"
expect 2 'tiny_cam.json: camera.resolution: each side must be in \[32, 4096\] px, got 1x1' "$PB" check "$tmp/tiny_cam.json"
sed 's/"resolution": \[[0-9, ]*\]/"resolution": [40000, 30000]/' "$ASSETS/scenes/fig10.json" > "$tmp/huge_cam.json"
expect 2 'got 40000x30000' timeout 60 "$PB" deliver --scene "$tmp/huge_cam.json" --object disk --method dipole --tracker camera

# A strategy row no push on a table could make is refused by line; the time limit holds.
{ echo "# pushbench strategy v1"; echo "px,py,rx,ry,sx,sy,dtheta,source"
  echo "-0.15,0.01,0.05,0,0.03,0.001,0.02,initial"; echo "-1500,100,500,0,300,10,0.02,initial"; } > "$tmp/far.csv"
expect 2 'far.csv:4:1: stance \(px, py\) is 1503' timeout 60 "$PB" deliver --object disk --strategy "$tmp/far.csv"
{ echo "# pushbench strategy v1"; echo "px,py,rx,ry,sx,sy,dtheta,source"
  for a in 0 1 2 3 4 5 6 7; do echo "$(awk -v a=$a 'BEGIN{t=a*0.785398; printf "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,0,initial", 10*cos(t), 10*sin(t), -0.05*cos(t), -0.05*sin(t), -0.03*cos(t), -0.03*sin(t)}')"; done; } > "$tmp/ten_m.csv"
expect 1 'timeout' timeout 120 "$PB" deliver --object box --strategy "$tmp/ten_m.csv" --time-limit 10
expect 1 '"time": (9\.|10\.0)' timeout 120 "$PB" deliver --object box --strategy "$tmp/ten_m.csv" --time-limit 10 --json
expect 2 '--time-limit: must be in \(0, 86400\] s' "$PB" deliver --object disk --method dipole --time-limit inf

# Seeds are whole numbers in [0, 2^64-1]; empty values are named.
expect 2 '--seed: must be a whole number in \[0, 18446744073709551615\], got .18446744073709551616.' "$PB" deliver --object disk --method dipole --seed 18446744073709551616
expect 2 '--seed: must be a whole number' "$PB" collect --object disk --samples 3 --out "$tmp/seed.csv" --seed -1
expect 2 '--seed: must be a whole number' "$PB" push --object disk --seed 1e3
expect 0 '' "$PB" push --object disk --forward 0.01 --seed 18446744073709551615
expect 2 '--goal: empty value after .=. \(give --goal=VALUE\)' "$PB" deliver --object disk --method dipole --goal=
expect 2 "--goal: expected 'x,y' \\(m\\) or 'x,y,theta' \\(m, m, degrees\\), got ''" "$PB" deliver --object disk --method dipole --goal ""
expect 2 "--goal: expected 'x,y' .*got '0.3,0.1,east'" "$PB" deliver --object disk --method dipole --goal=0.3,0.1,east
expect 2 "--goal: expected 'x,y' .*got '1,2,3,4'" "$PB" deliver --object disk --method dipole --goal=1,2,3,4
expect 2 "--goal: the heading must be in \\[-360, 360\\] degrees, got '0.3,0.1,400'" "$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1,400
expect 2 '--goal: a heading needs a learned method' "$PB" deliver --object disk --method dipole --goal=0.3,0.1,90

# A goal with a heading: delivered within 2.2 cm and 10 degrees, both reported.
"$PB" deliver --object disk --strategy "$tmp/disk.csv" --goal=0.3,0.1,180 --json >"$tmp/head.json" 2>/dev/null
if grep -q '"outcome": "success"' "$tmp/head.json" && grep -q '"goal_heading": 180.0,' "$tmp/head.json" &&
   awk -F': ' '/"final_heading_error"/ { e = $2 + 0; ok = (e < 0 ? -e : e) <= 10.0 } END { exit !ok }' "$tmp/head.json"; then
  passes=$((passes + 1))
else echo "FAIL: deliver --goal=0.3,0.1,180 must succeed within 10 degrees"; cat "$tmp/head.json"; fails=$((fails + 1)); fi

# experiment transfer: each strategy on its scaled copy and on the next object, frozen and adapting.
expect 0 '\| disk-x1.25 \| disk \| [0-9]+ \| [0-9]+ \|' "$PB" experiment transfer --objects disk,box --scales 1.25 --deliveries 20 --starts A,F --strategies "$tmp/trs" --out "$tmp/tr"
expect 0 '"to_95"' cat "$tmp/tr.json"
expect 2 '--deliveries: must be in \[20, 10000\]' "$PB" experiment transfer --objects disk,box --deliveries 5 --out "$tmp/tr"
expect 2 '--objects: give at least two' "$PB" experiment transfer --objects disk --out "$tmp/tr"
expect 2 'scale 9.*must be in \[0.2, 5\]' "$PB" experiment transfer --objects disk,box --scales 9 --strategies "$tmp/trs" --out "$tmp/tr"

# generate-objects: valid object files, the same for the same seed; never overwritten silently.
expect 0 'wrote .*unseen-02.json: [0-9]+ vertices' "$PB" generate-objects --count 3 --seed 5 --out "$tmp/gen"
expect 0 'ok .*unseen-00' "$PB" check "$tmp/gen/unseen-00.json" "$tmp/gen/unseen-02.json"
cp "$tmp/gen/unseen-01.json" "$tmp/gen1.json"
expect 2 'unseen-00.json exists; give --force' "$PB" generate-objects --count 3 --seed 5 --out "$tmp/gen"
expect 0 'wrote' "$PB" generate-objects --count 3 --seed 5 --out "$tmp/gen" --force
if cmp -s "$tmp/gen/unseen-01.json" "$tmp/gen1.json"; then passes=$((passes + 1))
else echo "FAIL: generate-objects must give the same objects for the same seed"; fails=$((fails + 1)); fi
expect 2 '--count: must be in \[1, 100\], got 0' "$PB" generate-objects --count 0 --out "$tmp/gen"

# generate-scenes: scene files that check accepts, the same bytes for the same seed, clear errors.
expect 0 'wrote .*gen3-01.json \(draw [0-9]+\): gen3-01: [0-9.]+ x [0-9.]+ m; ' "$PB" generate-scenes --count 2 --seed 3 --out "$tmp/scn"
expect 0 "ok .*gen3-00.json \(scene 'gen3-00'\)" "$PB" check "$tmp/scn/gen3-00.json" "$tmp/scn/gen3-01.json"
cp "$tmp/scn/gen3-01.json" "$tmp/scn1.json"
expect 2 'gen3-00.json exists; give --force' "$PB" generate-scenes --count 2 --seed 3 --out "$tmp/scn"
expect 0 'wrote' "$PB" generate-scenes --count 2 --seed 3 --out "$tmp/scn" --force
if cmp -s "$tmp/scn/gen3-01.json" "$tmp/scn1.json"; then passes=$((passes + 1))
else echo "FAIL: generate-scenes must give the same layouts for the same seed"; fails=$((fails + 1)); fi
expect 2 '--count: must be in \[1, 100\], got 0' "$PB" generate-scenes --count 0 --out "$tmp/scn"
expect 2 '--seed.*must be a whole number' "$PB" generate-scenes --seed -4 --out "$tmp/scn"
expect 2 '--out: /proc/pushbench-no/x: cannot create directory' "$PB" generate-scenes --out /proc/pushbench-no/x

# check: problems on stderr, the files that passed on stdout; --json survives names not UTF-8.
"$PB" check "$DATA/broken/clockwise.json" "$ASSETS/objects/box.json" >"$tmp/check.out" 2>"$tmp/check.err"
if grep -q INVALID "$tmp/check.out" || ! grep -q 'INVALID.*clockwise' "$tmp/check.err" || ! grep -q '^ok .*box' "$tmp/check.out"; then
  echo "FAIL: check must print problems on stderr and ok lines on stdout"; fails=$((fails + 1))
else passes=$((passes + 1)); fi
bad_name=$(printf '%s/bad\xff.json' "$tmp"); cp "$DATA/broken/clockwise.json" "$bad_name"
expect 2 '"valid": false' "$PB" check --json "$bad_name"

# collect onto an existing --out: refused without --resume or --force; --resume goes on.
expect 0 'wrote .*x3.csv: 3 samples' "$PB" collect --object disk --samples 3 --no-sync --out "$tmp/x3.csv"
expect 2 'x3.csv exists; give --resume to go on from its samples or --force to overwrite it' "$PB" collect --object disk --samples 5 --no-sync --out "$tmp/x3.csv"
expect 0 'wrote .*x3.csv: 5 samples \(5 initial' "$PB" collect --object disk --samples 5 --no-sync --out "$tmp/x3.csv" --resume
grep -c ',initial$' "$tmp/x3.csv" | grep -qx 5 && passes=$((passes + 1)) || { echo "FAIL: --resume must keep 3 and add 2 rows"; fails=$((fails + 1)); }
head -n -2 "$tmp/x3.csv" > "$tmp/cut.csv"; printf -- '-0.1,0.0' >> "$tmp/cut.csv"  # killed mid-row
expect 0 'incomplete last row ignored' "$PB" collect --object disk --samples 5 --no-sync --out "$tmp/cut.csv" --resume
expect 0 'wrote .*x3.csv: 2 samples' "$PB" collect --object disk --samples 2 --no-sync --out "$tmp/x3.csv" --force
expect 2 "holds a strategy for 'disk', not 'box'" "$PB" collect --object box --samples 5 --no-sync --out "$tmp/x3.csv" --resume

# collect --active: the pushes fill the stance x direction bins; the summary shows them
expect 0 'active collection; coverage: (3[0-6]) of 36 stance x direction bins filled' "$PB" collect --object irregular --samples 36 --active --no-sync --out "$tmp/act.csv"
expect 0 '"collection": "active"' "$PB" collect --object irregular --samples 40 --active --no-sync --out "$tmp/act.csv" --resume --json
expect 0 'random collection; coverage: ' "$PB" collect --object irregular --samples 36 --no-sync --out "$tmp/rnd.csv"
expect 2 'rnd.csv was collected with random pushes; leave out --active to go on with it' "$PB" collect --object irregular --samples 40 --active --no-sync --out "$tmp/rnd.csv" --resume
expect 2 'act.csv was collected with --active; give --active to go on with it' "$PB" collect --object irregular --samples 40 --no-sync --out "$tmp/act.csv" --resume
expect 0 'wrote .*cov.png \(1600 x 1600 px' "$PB" figure coverage --strategy "$tmp/rnd.csv" --strategy "$tmp/act.csv" --out "$tmp/cov.png"
expect 2 "x3.csv: a strategy for 'disk', not 'irregular'" "$PB" figure coverage --strategy "$tmp/act.csv" --strategy "$tmp/x3.csv" --out "$tmp/cov2.png"
expect 2 'strategy is required' "$PB" figure coverage --out "$tmp/cov3.png"
expect 2 'cannot open strategy' "$PB" figure coverage --strategy "$tmp/none.csv"
# Fig. 9 at 50 samples, active beside random on the same queries: the issue's bound (>= 90 %)
expect 0 '\| 50 \| [0-9]+ \| (90|100) \|' "$PB" experiment learning --objects irregular --counts 50 --collections random,active --strategies "$tmp/ls" --out "$tmp/la"
expect 0 '\| irregular \| active \| 50 \(0\) \| (8[0-9]|9[0-9]|100) %' cat "$tmp/la.md"
expect 2 "collections: 'random' or 'active', got 'magic'" "$PB" experiment learning --collections magic --strategies "$tmp/ls" --out "$tmp/la"
expect 2 "methods: 'learned', 'active' or 'dipole', got 'magic'" "$PB" experiment table --methods magic --strategies "$tmp/ls" --out "$tmp/la"
expect 2 'active-samples: must be in' "$PB" experiment table --active-samples -1 --strategies "$tmp/ls" --out "$tmp/la"

finish
