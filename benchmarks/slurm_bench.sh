#!/usr/bin/env bash
# A sweep on a single-node Slurm against one process, in the same run: Fig. 11 (the paper's six
# objects, 720 trials at 10 per cell) as `--slurm 4` (a task a CPU) and as one process with `--threads 2`,
# in pairs that alternate so that a drift in the machine's speed falls on both; wall time from
# the command to the results written (for Slurm: submission to the merge, watched by
# `experiment status --watch`). Then what Slurm adds per task: arrays of empty tasks, from
# submission to the last one leaving the queue. Every pair's results are compared byte for byte.
# Usage: slurm_bench.sh PUSHBENCH [PAIRS [TRIALS]]   (TRIALS per cell, 10 as the paper; as
# root: it starts munged, slurmctld and slurmd)
set -uo pipefail
PB=$(realpath "$1")
PAIRS=${2:-3}
TRIALS=${3:-10}
skip() {
  echo "cannot run: $*"
  exit 1
}
source "$(dirname "$0")/../tests/app/slurm_cluster.sh"

now() { date +%s.%N; }
secs() { python3 -c 'import sys; print(f"{float(sys.argv[2]) - float(sys.argv[1]):.1f}")' "$1" "$2"; }

sweep=(experiment table --trials "$TRIALS" --strategies "$W/s")
"$PB" "${sweep[@]}" --collect-only > "$W/collect.log" 2>&1 || skip "the strategies: $(tail -1 "$W/collect.log")"
echo "machine: $(nproc) CPUs, $(awk '/model name/ {$1=$2=$3=""; print; exit}' /proc/cpuinfo)"
echo "Fig. 11, $TRIALS trials per cell"
echo "pair  one process --threads 2 (s)  --slurm 4 (s)  ratio  same bytes"
for p in $(seq "$PAIRS"); do
  t0=$(now)
  "$PB" "${sweep[@]}" --threads 2 --out "$W/one-$p" > /dev/null 2>&1
  t1=$(now)
  "$PB" "${sweep[@]}" --slurm 4 --out "$W/a-$p" > "$W/submit-$p.log" 2>&1
  "$PB" experiment status "$W/a-$p" --watch --interval 0.1 > /dev/null 2>&1
  t2=$(now)
  same=no
  cmp -s "$W/one-$p.json" "$W/a-$p.json" && cmp -s "$W/one-$p.md" "$W/a-$p.md" && same=yes
  one=$(secs "$t0" "$t1") slurm=$(secs "$t1" "$t2")
  echo "$p     $one                          $slurm          $(python3 -c "print(f'{$slurm / $one:.2f}')")   $same"
done

# Slurm's own cost per task: arrays of 8 tasks that do nothing, a CPU each.
echo "empty 8-task arrays, submission to the queue empty (s):"
for r in 1 2 3; do
  t0=$(now)
  id=$(sbatch --parsable --array=0-7 --cpus-per-task=1 --output=/dev/null --wrap true)
  wait_jobs "$id"
  t1=$(now)
  echo "  run $r: $(secs "$t0" "$t1") s for 8 tasks, $(python3 -c "print(f'{($t1 - $t0) / 8:.2f}')") s per task"
done
