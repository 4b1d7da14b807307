#!/usr/bin/env bash
# A sweep as a Slurm job array on a real, single-node Slurm started here (Debian's slurm-wlm and
# munge): munged, slurmctld and slurmd on state, spool, log and pid files of this test's own
# directory and ports of its own, stopped at the end whatever happens. Checked:
#   - Fig. 11 on two objects as a 4-task array with an afterok merge gives the bytes of the same
#     sweep run in one process;
#   - a task cancelled mid-run and submitted again (--resume) gives the same bytes.
# Skips (exit 77) with the reason where this machine cannot run the daemons.
# Usage: slurm_test.sh PUSHBENCH
set -uo pipefail
PB=$(realpath "$1")
skip() {
  echo "SKIP: $*"
  exit 77
}
[ "$(id -u)" -eq 0 ] || skip "the daemons run as root here (SlurmUser=root, munged --force)"
for b in munged slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$b" > /dev/null || skip "$b is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"
done

W=$(mktemp -d /tmp/pushbench-slurm.XXXXXX)
chmod 755 "$W"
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

stop_all() {
  # Jobs first, then the daemons this test started (by their pid files), then munged.
  [ -f "$W/slurm.conf" ] && SLURM_CONF=$W/slurm.conf scancel --quiet --user=root 2> /dev/null
  for p in slurmd slurmctld; do
    [ -f "$W/$p.pid" ] && kill "$(cat "$W/$p.pid")" 2> /dev/null
  done
  for p in slurmd slurmctld; do
    for _ in $(seq 100); do
      [ -f "$W/$p.pid" ] && kill -0 "$(cat "$W/$p.pid")" 2> /dev/null || break
      sleep 0.05
    done
    [ -f "$W/$p.pid" ] && kill -9 "$(cat "$W/$p.pid")" 2> /dev/null
  done
  [ -S "$W/munge/socket" ] && munged --stop --socket="$W/munge/socket" > /dev/null 2>&1
  rm -rf "$W"
}
trap stop_all EXIT

# --- munge: a key and a socket of this test's own ---
mkdir -p "$W/munge" "$W/state" "$W/spool" "$W/out"
dd if=/dev/urandom of="$W/munge/key" bs=1024 count=1 status=none
chown -R munge:munge "$W/munge"
chmod 700 "$W/munge"
chmod 400 "$W/munge/key"
munged --force --socket="$W/munge/socket" --key-file="$W/munge/key" \
  --log-file="$W/munge/log" --pid-file="$W/munge/pid" --seed-file="$W/munge/seed" \
  > "$W/munged.out" 2>&1 || skip "munged does not start here: $(tail -1 "$W/munged.out")"

# --- slurm.conf: localhost, its CPUs and memory, two free ports ---
free_port() { python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
CPUS=$(nproc)
MEM=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))  # MB: half of it
cat > "$W/slurm.conf" << EOF
ClusterName=pushbench-test
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$W/munge/socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
StateSaveLocation=$W/state
SlurmdSpoolDir=$W/spool
SlurmctldPidFile=$W/slurmctld.pid
SlurmdPidFile=$W/slurmd.pid
SlurmctldLogFile=$W/slurmctld.log
SlurmdLogFile=$W/slurmd.log
NodeName=localhost NodeHostname=localhost CPUs=$CPUS RealMemory=$MEM State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF=$W/slurm.conf
slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start here: $(tail -3 "$W/slurmctld.log" 2> /dev/null)"
slurmd -f "$SLURM_CONF" -N localhost || skip "slurmd does not start here: $(tail -3 "$W/slurmd.log" 2> /dev/null)"
# Wait for a state: the node idle (a few seconds); give up after 60 s with the daemons' logs.
for i in $(seq 600); do
  [ "$(sinfo -h -n localhost -o %t 2> /dev/null)" = "idle" ] && break
  [ "$i" -eq 600 ] && { tail -5 "$W/slurmctld.log" "$W/slurmd.log"; skip "the node never came idle"; }
  sleep 0.1
done
echo "slurm: node localhost idle, $CPUS CPUs"

# Waits until none of the given jobs is queued or running (bounded: 20 minutes).
wait_jobs() {
  for _ in $(seq 12000); do
    [ -z "$(squeue -h -j "$1" -o %i 2> /dev/null)" ] && return 0
    sleep 0.1
  done
  echo "FAIL: jobs $1 still queued after 20 minutes"
  squeue
  return 1
}

# --- the sweep: Fig. 11 on two objects; its strategies collected once, before the array ---
sweep=(experiment table --objects disk,L-shape --strategies "$W/s")
"$PB" "${sweep[@]}" --out "$W/one" > "$W/one.log" 2>&1
check "the one-process sweep writes its results" [ -f "$W/one.json" ]

# A 4-task array of the same sweep (--shard i/4 --resume into one directory) and a merge that
# depends on it.
submit_array() {
  local prefix=$1 tasks=$2
  cat > "$W/$prefix-task.sh" << EOF
#!/bin/bash
exec "$PB" ${sweep[*]} --threads 1 --shard \${SLURM_ARRAY_TASK_ID}/4 --resume --out "$W/out/$prefix-\${SLURM_ARRAY_TASK_ID}"
EOF
  chmod +x "$W/$prefix-task.sh"
  sbatch --parsable --array="$tasks" --cpus-per-task=1 --output="$W/out/$prefix-%a.log" \
    "$W/$prefix-task.sh"
}
submit_merge() {
  local prefix=$1 after=$2
  sbatch --parsable --dependency=afterok:"$after" --output="$W/out/$prefix-merge.log" \
    --wrap "\"$PB\" experiment merge --out \"$W/$prefix\" $W/out/$prefix-0.json $W/out/$prefix-1.json $W/out/$prefix-2.json $W/out/$prefix-3.json"
}

array=$(submit_array a 0-3)
merge=$(submit_merge a "$array")
echo "submitted array $array and merge $merge"
wait_jobs "$array,$merge"
check "the array's merge wrote its results" [ -f "$W/a.json" ]
check "the merged JSON is the one-process JSON, byte for byte" cmp -s "$W/one.json" "$W/a.json"
check "the merged table is the one-process table, byte for byte" cmp -s "$W/one.md" "$W/a.md"

# --- a task cancelled mid-run, then submitted again, goes on from its journal ---
array=$(submit_array b 0-3)
# Wait for a state: task 2's journal holds its header and at least two trials.
for _ in $(seq 6000); do
  j="$W/out/b-2.partial.jsonl"
  [ -f "$j" ] && [ "$(wc -l < "$j")" -ge 3 ] && break
  [ -f "$W/out/b-2.json" ] && break
  sleep 0.05
done
scancel "${array}_2"
wait_jobs "$array"
cut_lines=$([ -f "$W/out/b-2.partial.jsonl" ] && wc -l < "$W/out/b-2.partial.jsonl" || echo 0)
echo "task 2 cancelled with $cut_lines journal lines"
check "the cancelled task left its journal and no results" \
  test -f "$W/out/b-2.partial.jsonl" -a ! -f "$W/out/b-2.json"
again=$(submit_array b 2)
merge=$(submit_merge b "$again")
wait_jobs "$again,$merge"
check "the task submitted again took its journal up" grep -q 'resuming .* trials were done' "$W/out/b-2.log"
check "after the cancel and the resubmission the merged JSON is the one-process JSON" \
  cmp -s "$W/one.json" "$W/b.json"
check "... and the merged table the one-process table" cmp -s "$W/one.md" "$W/b.md"

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
