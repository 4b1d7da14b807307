#!/usr/bin/env bash
# A sweep as a Slurm job array on a real, single-node Slurm started here (Debian's slurm-wlm and
# munge): munged, slurmctld and slurmd on state, spool, log and pid files of this test's own
# directory and ports of its own, stopped at the end whatever happens. Checked:
#   - experiment table --slurm 4 (Fig. 11 on two objects): a collection job, a 4-task array and
#     an afterok merge give the bytes of the same sweep run in one process; the scripts it
#     submits are those its dry run prints; status --watch follows it until the merge is written;
#     a task requeued mid-run (scontrol requeue) goes on from its journal to the same bytes;
#   - a task cancelled mid-run: the watch ends saying so, and the sweep submitted again with
#     --resume runs that shard alone, from its journal, to the same bytes.
# Skips (exit 77) with the reason where this machine cannot run the daemons.
# Usage: slurm_test.sh PUSHBENCH
set -uo pipefail
PB=$(realpath "$1")
skip() {
  echo "SKIP: $*"
  exit 77
}
passes=0 fails=0
check() {
  local what=$1
  shift
  if "$@"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $what"
    fails=$((fails + 1))
  fi
}

source "$(dirname "$0")/slurm_cluster.sh"

# --- the sweep: Fig. 11 on two objects, in one process ---
# (30 trials a cell: 180 a task, so that a task is still running when it is requeued or
# cancelled, however busy the machine is)
sweep=(experiment table --objects disk,L-shape --trials 30)
"$PB" "${sweep[@]}" --strategies "$W/s" --out "$W/one" > "$W/one.log" 2>&1
check "the one-process sweep writes its results" [ -f "$W/one.json" ]

# The ids of the jobs a submission made (PREFIX.slurm/jobs.json): all of them, or one.
job_ids() {
  python3 -c 'import json, sys; j = json.load(open(sys.argv[1])); print(",".join(j[k] for k in sys.argv[2:] if j[k]))' "$1.slurm/jobs.json" "${@:2}"
}

# Waits for a state: the journal of the shard at prefix $1 holds its header and at least two
# trials (or the shard is done, which the caller's check reports); bounded: 5 minutes.
wait_two_trials() {
  for _ in $(seq 6000); do
    [ -f "$1.partial.jsonl" ] && [ "$(wc -l < "$1.partial.jsonl")" -ge 3 ] && return
    [ -f "$1.json" ] && return
    sleep 0.05
  done
}

# --- the same with --slurm 4: a collection job, a 4-task array and a merge after it ---
# (strategies of its own, so that the collection job collects them)
"$PB" "${sweep[@]}" --strategies "$W/sa" --slurm 4 --slurm-dry-run --out "$W/a" > "$W/dry.txt" 2>&1
"$PB" "${sweep[@]}" --strategies "$W/sa" --slurm 4 --out "$W/a" > "$W/submit.txt" 2>&1
cat "$W/submit.txt"
check "the submission names its three jobs" \
  grep -qE '^submitted table: collection job [0-9]+, array job [0-9]+ \(tasks 0,1,2,3 of 4\), merge job [0-9]+$' "$W/submit.txt"
# The scripts submitted are the ones the dry run printed.
scripts_as_dry() {
  python3 -c 'import sys; dry = open(sys.argv[1]).read(); sys.exit(0 if all(open(f).read() in dry for f in sys.argv[2:]) else 1)' \
    "$W/dry.txt" "$W"/a.slurm/collect.sh "$W"/a.slurm/array.sh "$W"/a.slurm/merge.sh
}
check "the submitted scripts are the dry run's" scripts_as_dry
# The progress view follows it until the merge is written.
"$PB" experiment status "$W/a" --watch --interval 0.2 > "$W/watch.txt" 2>&1 &
watch=$!
# Task 1 requeued mid-run (what Slurm does when a node is lost): killed, queued again (Slurm
# makes a requeued job wait about two minutes), and run from its journal.
wait_two_trials "$W/a.shard-1-of-4"
check "task 1 is still running when it is requeued" test ! -f "$W/a.shard-1-of-4.json"
check "task 1 requeued mid-run" scontrol requeue "$(job_ids "$W/a" array)_1"
wait_jobs "$(job_ids "$W/a" collect array merge)"
check "the requeued task took its journal up" grep -q 'resuming .*a.shard-1-of-4.partial.jsonl: [0-9]* of 180 trials were done' "$W/a.slurm/task-1.log"
wait $watch
check "status --watch ends once the merge is written" test $? -eq 0
check "... with its view of the sweep" grep -qE '^  all +720/720 +[0-9]+ +100 %$' "$W/watch.txt"
check "the collection job collected the strategies" grep -q 'collected .*sa/L-shape.csv' "$W/a.slurm/collect.log"
check "... and the tasks reused them" grep -q 'reusing .*sa/L-shape.csv' "$W/a.slurm/task-3.log"
check "the merged JSON is the one-process JSON, byte for byte" cmp -s "$W/one.json" "$W/a.json"
check "the merged table is the one-process table, byte for byte" cmp -s "$W/one.md" "$W/a.md"

# --- a task cancelled mid-run, then the sweep submitted again, goes on from its journal ---
"$PB" "${sweep[@]}" --strategies "$W/sa" --slurm 4 --out "$W/b" > "$W/submit-b.txt" 2>&1
wait_two_trials "$W/b.shard-2-of-4"
j="$W/b.shard-2-of-4.partial.jsonl"
scancel "$(job_ids "$W/b" array)_2"
wait_jobs "$(job_ids "$W/b" collect array merge)"
cut_lines=$([ -f "$j" ] && wc -l < "$j" || echo 0)
echo "task 2 cancelled with $cut_lines journal lines"
check "the cancelled task left its journal and no results" \
  test -f "$j" -a ! -f "$W/b.shard-2-of-4.json"
"$PB" experiment status "$W/b" --watch --interval 0.2 > "$W/watch-b.txt" 2>&1
check "status --watch says the jobs ended without the results (exit 1)" test $? -eq 1
check "... naming the logs" grep -q 'the Slurm jobs have left the queue and the results are not written; see .*b.slurm/\*.log' "$W/watch-b.txt"
check "... and the cancelled shard part-way" grep -qE '^  2/4 +[0-9]+/180 +[0-9]+ +running$' "$W/watch-b.txt"
"$PB" "${sweep[@]}" --strategies "$W/sa" --slurm 4 --resume --out "$W/b" > "$W/submit-b2.txt" 2>&1
cat "$W/submit-b2.txt"
check "submitted again, only the shard not done is in the array" grep -q '(tasks 2 of 4)' "$W/submit-b2.txt"
wait_jobs "$(job_ids "$W/b" collect array merge)"
check "the task submitted again took its journal up" grep -q 'resuming .* trials were done' "$W/b.slurm/task-2.log"
check "after the cancel and the resubmission the merged JSON is the one-process JSON" \
  cmp -s "$W/one.json" "$W/b.json"
check "... and the merged table the one-process table" cmp -s "$W/one.md" "$W/b.md"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
