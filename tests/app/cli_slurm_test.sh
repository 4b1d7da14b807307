#!/usr/bin/env bash
# experiment --slurm and experiment status without a cluster: the flags refused, the scripts a
# dry run prints checked against the options given, a submission through a stand-in sbatch
# (what it is called with, the journals and scripts it leaves), the scripts run by hand as Slurm
# would run them (a task killed and run again, a task whose scene changed since), the merge
# against one process byte for byte, and the progress view throughout.
source "$(dirname "$0")/cli_lib.sh" "$@"
PB=$(realpath "$PB")

# A stand-in sbatch on PATH: records each call's arguments, answers ids 101, 102, ...; and a
# squeue that knows no job (every job has left the queue).
mkdir -p "$tmp/bin"
cat > "$tmp/bin/sbatch" << 'EOF'
#!/bin/bash
n=$(($(cat "$FAKE/count" 2> /dev/null || echo 100) + 1))
echo "$n" > "$FAKE/count"
echo "$*" >> "$FAKE/calls"
echo "$n;cluster"
EOF
printf '#!/bin/bash\nexit 0\n' > "$tmp/bin/squeue"
chmod +x "$tmp/bin/sbatch" "$tmp/bin/squeue"
export FAKE=$tmp/fake
mkdir -p "$FAKE"
FAKEPATH=$tmp/bin:$PATH

# --- flags that do not go together, and bad values: exit 2, naming the flag ---
t=(experiment table --objects disk --starts F --trials 2 --methods dipole --strategies "$tmp/s")
expect 2 '--shard: --slurm 2 divides the whole sweep itself' "$PB" "${t[@]}" --slurm 2 --shard 0/2 --out "$tmp/x"
expect 2 '--slurm-dry-run: goes with --slurm N' "$PB" "${t[@]}" --slurm-dry-run --out "$tmp/x"
expect 2 '--slurm-args: goes with --slurm N' "$PB" "${t[@]}" --slurm-args "--partition=a" --out "$tmp/x"
expect 2 '--slurm: the number of array tasks must be at least 1' "$PB" "${t[@]}" --slurm -1 --out "$tmp/x"
expect 2 "--slurm-args: 'short' is not one of sbatch's flags" "$PB" "${t[@]}" --slurm 2 --slurm-args "short" --out "$tmp/x"
expect 2 '--slurm-args: --array is set by pushbench' "$PB" "${t[@]}" --slurm 2 --slurm-args "-p short --array=0-3" --out "$tmp/x"
expect 2 "--slurm-args: unterminated ' in" "$PB" "${t[@]}" --slurm 2 --slurm-args "--comment='a b" --out "$tmp/x"
expect 2 '--slurm 9: the sweep has 2 trials; give at most 2 tasks' "$PB" "${t[@]}" --slurm 9 --out "$tmp/x"
expect 2 '--collect-only: the Slurm collection job runs it' "$PB" "${t[@]}" --slurm 2 --collect-only --out "$tmp/x"
expect 2 'slurm' "$PB" experiment transfer --objects disk,box --slurm 2 --out "$tmp/x"
expect 2 '--slurm: cannot run sbatch .*--slurm-dry-run shows the jobs' env PATH=/nonexistent "$PB" "${t[@]}" --slurm 2 --out "$tmp/x"
no_file "$tmp/s" "$tmp/x.slurm" "$tmp/x.shard-0-of-2.partial.jsonl"

# --- a dry run: its scripts say what the options say, and nothing is written ---
"$PB" experiment placement --objects disk --trials 6 --strategies "$tmp/s" --threads 2 --shard 0/1 --slurm 3 \
  --slurm-args "--partition=short --time=0:30:00" --slurm-dry-run --out "$tmp/p" > "$tmp/dry" 2> "$tmp/dry.err"
dry_ok() {
  local n
  n=$(grep -c '^#   sbatch --parsable --partition=short --time=0:30:00 ' "$tmp/dry")
  [ "$n" -eq 3 ] || { echo "  three sbatch calls with --slurm-args, got $n"; return 1; }
  grep -qF "#   sbatch --parsable --partition=short --time=0:30:00 '--dependency=afterok:<collect>' --kill-on-invalid-dep=yes $tmp/p.slurm/array.sh" "$tmp/dry" || { echo "  the array after the collection"; return 1; }
  grep -qF "'--dependency=afterok:<array>' --kill-on-invalid-dep=yes $tmp/p.slurm/merge.sh" "$tmp/dry" || { echo "  the merge after the array"; return 1; }
  [ "$(grep -c '^#SBATCH --cpus-per-task=2$' "$tmp/dry")" -eq 3 ] || { echo "  --threads 2 as the jobs' CPUs"; return 1; }
  grep -qx '#SBATCH --array=0-2' "$tmp/dry" || { echo "  three tasks"; return 1; }
  grep -qx '#SBATCH --requeue' "$tmp/dry" || { echo "  tasks requeued"; return 1; }
  grep -qx "#SBATCH --chdir=$PWD" "$tmp/dry" || { echo "  the jobs run where it was submitted"; return 1; }
  grep -qF "experiment placement --objects disk --trials 6 --strategies $tmp/s --threads \"\${SLURM_CPUS_PER_TASK:-1}\" --collect-only" "$tmp/dry" || { echo "  the collection's command"; return 1; }
  grep -qF "experiment placement --objects disk --trials 6 --strategies $tmp/s --threads \"\${SLURM_CPUS_PER_TASK:-1}\" --shard \"\$i/3\" --resume --out $tmp/p.shard-\"\$i\"-of-3" "$tmp/dry" || { echo "  the task's command"; return 1; }
  grep -qF "experiment merge --out $tmp/p $tmp/p.shard-0-of-3.json $tmp/p.shard-1-of-3.json $tmp/p.shard-2-of-3.json" "$tmp/dry" || { echo "  the merge's command"; return 1; }
  ! grep -E '^exec ' "$tmp/dry" | grep -qE -- '--slurm|--threads 2|--shard 0/1' || { echo "  the jobs' commands keep --slurm, --threads or --shard"; return 1; }
}
if dry_ok; then passes=$((passes + 1)); else echo "FAIL: the dry run's scripts"; sed 's/^/  | /' "$tmp/dry" "$tmp/dry.err"; fails=$((fails + 1)); fi
no_file "$tmp/s" "$tmp/p.slurm" "$tmp/p.shard-0-of-3.partial.jsonl"

# --- one process, to compare with ---
cp "$ASSETS/scenes/fig10.json" "$tmp/scene.json"
sweep=(experiment table --objects disk --starts F,B --trials 3 --tracker camera --scene "$tmp/scene.json" --strategies "$tmp/s")
"$PB" "${sweep[@]}" --threads 1 --out "$tmp/one" > /dev/null 2>&1
check_file "$tmp/one.json"
expect 0 'all +12/12 +[0-9]+ +100 %' "$PB" experiment status "$tmp/one"
expect 0 "written: $tmp/one.json and $tmp/one.md \(12 trials" "$PB" experiment status "$tmp/one" --watch

# --- submitted through the stand-in sbatch ---
expect 0 'submitted table: collection job 101, array job 102 \(tasks 0,1,2 of 3\), merge job 103' \
  env PATH="$FAKEPATH" "$PB" "${sweep[@]}" --slurm 3 --slurm-args "--partition=short" --out "$tmp/a"
calls_ok() {
  [ "$(sed -n 1p "$FAKE/calls")" = "--parsable --partition=short $tmp/a.slurm/collect.sh" ] &&
    [ "$(sed -n 2p "$FAKE/calls")" = "--parsable --partition=short --dependency=afterok:101 --kill-on-invalid-dep=yes $tmp/a.slurm/array.sh" ] &&
    [ "$(sed -n 3p "$FAKE/calls")" = "--parsable --partition=short --dependency=afterok:102 --kill-on-invalid-dep=yes $tmp/a.slurm/merge.sh" ]
}
if calls_ok; then passes=$((passes + 1)); else echo "FAIL: sbatch's calls"; sed 's/^/  | /' "$FAKE/calls"; fails=$((fails + 1)); fi
for i in 0 1 2; do check_file "$tmp/a.shard-$i-of-3.partial.jsonl"; done
expect 0 '"array": "102"' cat "$tmp/a.slurm/jobs.json"
# Every shard's count is known before any task starts.
"$PB" experiment status "$tmp/a" > "$tmp/st" 2>&1
if grep -q 'Slurm jobs: collection 101, array 102, merge 103' "$tmp/st" && [ "$(grep -cE '^  [0-2]/3 +0/4 +0 +waiting$' "$tmp/st")" -eq 3 ] &&
  grep -qE '^  all +0/12 +0 +0 %, time left not known yet$' "$tmp/st"; then passes=$((passes + 1))
else echo "FAIL: the view of a sweep just submitted"; sed 's/^/  | /' "$tmp/st"; fails=$((fails + 1)); fi
expect 2 "a.shard-0-of-3.partial.jsonl: a shard of a sweep is there; --resume submits" \
  env PATH="$FAKEPATH" "$PB" "${sweep[@]}" --slurm 3 --out "$tmp/a"

# --- the jobs, run by hand as Slurm runs them ---
expect 0 'the strategies of the sweep are in' bash "$tmp/a.slurm/collect.sh"
expect 0 "wrote $tmp/a.shard-0-of-3.json \(4 trials\)" env SLURM_ARRAY_TASK_ID=0 bash "$tmp/a.slurm/array.sh"
# Task 1 killed once two trials are journaled (a state, not a time).
SLURM_ARRAY_TASK_ID=1 bash "$tmp/a.slurm/array.sh" > /dev/null 2>&1 & task=$!
j1=$tmp/a.shard-1-of-3.partial.jsonl
while kill -0 $task 2> /dev/null; do [ "$(wc -l < "$j1")" -ge 3 ] && break; sleep 0.02; done
kill -9 $task 2> /dev/null; wait $task 2> /dev/null
if [ ! -f "$tmp/a.shard-1-of-3.json" ] && [ "$(wc -l < "$j1")" -ge 3 ]; then
  passes=$((passes + 1))
  "$PB" experiment status "$tmp/a" > "$tmp/st" 2>&1
  if grep -qE '^  0/3 +4/4 +[0-4] +done$' "$tmp/st" && grep -qE '^  1/3 +[23]/4 +[0-3] +running$' "$tmp/st" &&
    grep -qE '^  2/3 +0/4 +0 +waiting$' "$tmp/st" && grep -qE '^  all +[67]/12 .*about .* left \([0-9.]+ trials/min\)$' "$tmp/st"; then
    passes=$((passes + 1))
  else echo "FAIL: the view of a sweep part-way"; sed 's/^/  | /' "$tmp/st"; fails=$((fails + 1)); fi
else
  echo "FAIL: task 1 could not be killed part-way"; fails=$((fails + 1))
fi
expect 0 'resuming .*a.shard-1-of-3.partial.jsonl: [23] of 4 trials were done' env SLURM_ARRAY_TASK_ID=1 bash "$tmp/a.slurm/array.sh"
expect 0 'a.shard-1-of-3.json: this sweep is done \(4 trials\); nothing to resume' env SLURM_ARRAY_TASK_ID=1 bash "$tmp/a.slurm/array.sh"
# The scene edited after the submission: task 2 is refused, naming why.
sed 's/"latency": 0.030}/"latency": 0.030, "noise_stream": 1}/' "$ASSETS/scenes/fig10.json" > "$tmp/scene.json"
expect 2 'a.shard-2-of-3.partial.jsonl: was started with other options \(input_files \(the scene or object files were edited\) differ' \
  env SLURM_ARRAY_TASK_ID=2 bash "$tmp/a.slurm/array.sh"
cp "$ASSETS/scenes/fig10.json" "$tmp/scene.json"
# Submitted again with --resume: only the shard not done is in the array.
rm -f "$FAKE/calls"
expect 0 'array job 105 \(tasks 2 of 3\), merge job 106' env PATH="$FAKEPATH" "$PB" "${sweep[@]}" --slurm 3 --resume --out "$tmp/a"
expect 0 '^#SBATCH --array=2$' cat "$tmp/a.slurm/array.sh"
expect 0 "wrote $tmp/a.shard-2-of-3.json \(4 trials\)" env SLURM_ARRAY_TASK_ID=2 bash "$tmp/a.slurm/array.sh"
# Every job gone (the stand-in squeue knows none) and no merge written: the watch says so.
expect 1 'the Slurm jobs have left the queue and the results are not written; see .*a.slurm/\*.log' \
  env PATH="$FAKEPATH" "$PB" experiment status "$tmp/a" --watch --interval 0.05
# A jobs file that is not --slurm's (ids that are no job ids): no Slurm view, nothing run.
cp "$tmp/a.slurm/jobs.json" "$tmp/jobs.json"
printf '{"collect": "1; touch %s/ran", "array": 7, "merge": "3"}' "$tmp" > "$tmp/a.slurm/jobs.json"
expect 0 '^/.*a: 3 shards$' env PATH="$FAKEPATH" "$PB" experiment status "$tmp/a"
no_file "$tmp/ran"
mv "$tmp/jobs.json" "$tmp/a.slurm/jobs.json"
expect 0 "wrote $tmp/a.json \(12 trials\)" bash "$tmp/a.slurm/merge.sh"
if cmp -s "$tmp/one.json" "$tmp/a.json" && cmp -s "$tmp/one.md" "$tmp/a.md"; then passes=$((passes + 1))
else echo "FAIL: the merged shards differ from the one-process run"; fails=$((fails + 1)); fi
expect 0 'written: .*a.json and .*a.md \(12 trials' env PATH="$FAKEPATH" "$PB" experiment status "$tmp/a" --watch --interval 0.05

# --- shards run by hand, without --out: each has its own files ---
mkdir -p "$tmp/hand"
(cd "$tmp/hand" && "$PB" experiment table --objects disk --starts F --trials 2 --methods dipole --strategies "$tmp/s" --shard 1/2 > "$tmp/byhand.log" 2>&1) || cat "$tmp/byhand.log"
check_file "$tmp/hand/out/table.shard-1-of-2.json"
expect 0 '^  0/2 +0/\? +0 +not started$' "$PB" experiment status "$tmp/hand/out/table"
expect 2 'no sweep there' "$PB" experiment status "$tmp/nothing"
expect 2 "one.json.json, .*; give the sweep's PREFIX, without .json" "$PB" experiment status "$tmp/one.json"
expect 2 '--interval: must be in' "$PB" experiment status "$tmp/one" --interval 0

finish
