#!/usr/bin/env bash
# A single-node Slurm on this machine, for the tests and the benchmark that need a real one
# (sourced): Debian's munged, slurmctld and slurmd on a directory ($W) and ports of their own,
# the node idle before it returns, everything stopped and removed on exit (a trap) whatever
# happens. skip REASON is the caller's: the test exits 77 with it, the benchmark 1.
# Gives: W (the directory), SLURM_CONF, CPUS, and wait_jobs IDS (until none of the jobs is
# queued or running; bounded).
[ "$(id -u)" -eq 0 ] || skip "the daemons run as root here (SlurmUser=root, munged --force)"
for b in munged slurmctld slurmd sbatch squeue sinfo scancel; do
  command -v "$b" > /dev/null || skip "$b is not installed (scripts/install-deps.sh installs slurm-wlm and munge)"
done

W=$(mktemp -d /tmp/pushbench-slurm.XXXXXX)
chmod 755 "$W"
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
