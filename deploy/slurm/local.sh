#!/usr/bin/env bash
# A single-node Slurm cluster on 127.0.0.1 in a directory of its own: munged, slurmctld and
# slurmd started in the foreground as this shell's children, their pids in DIR/*.pid, stopped by
# those pids. For trying the Slurm scripts and for the tests; run it inside a network namespace
# of its own (unshare -n) so that nothing listens beyond loopback:
#
#   unshare -n bash -c 'ip link set lo up; deploy/slurm/local.sh up DIR; ...; deploy/slurm/local.sh down DIR'
#
# After `up`, export SLURM_CONF=DIR/slurm.conf for sbatch, squeue and sinfo.
# Needs slurm-wlm and munge (Debian), and root (slurmd starts jobs as their user).
set -euo pipefail
cmd=${1:?usage: local.sh up|down DIR}
dir=$(realpath -m "${2:?usage: local.sh up|down DIR}")

down() {
  for d in slurmd slurmctld munged; do
    if [ -f "$dir/$d.pid" ]; then
      pid=$(cat "$dir/$d.pid")
      kill "$pid" 2>/dev/null || true
      # Wait for it to go (bounded: 10 s, then SIGKILL).
      for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null || true
      rm -f "$dir/$d.pid"
    fi
  done
}

case $cmd in
down) down; exit 0 ;;
up) ;;
*) echo "usage: local.sh up|down DIR" >&2; exit 2 ;;
esac

for t in munged mungekey slurmctld slurmd sinfo; do
  command -v "$t" >/dev/null || { echo "local.sh: $t not found (apt-get install slurm-wlm munge)" >&2; exit 3; }
done
mkdir -p "$dir"/{state,spool,log}
chmod 700 "$dir"
cpus=$(nproc)
mem=$(($(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2))
conf=$dir/slurm.conf
cat >"$conf" <<CONF
ClusterName=dynpush-local
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=6817
SlurmdPort=6818
SlurmUser=$(id -un)
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pidfile
SlurmdPidFile=$dir/slurmd.pidfile
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/backfill
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=lab Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF

# munge: a fresh key, its socket in DIR.
rm -f "$dir/munge.key"
mungekey --create --keyfile="$dir/munge.key" >/dev/null
chmod 400 "$dir/munge.key"
munged --foreground --force --socket="$dir/munge.sock" --key-file="$dir/munge.key" \
  --pid-file="$dir/munged.pidfile" --log-file="$dir/log/munged.log" --seed-file="$dir/munge.seed" \
  >>"$dir/log/munged.out" 2>&1 &
echo $! >"$dir/munged.pid"
for _ in $(seq 100); do [ -S "$dir/munge.sock" ] && break; sleep 0.1; done
[ -S "$dir/munge.sock" ] || { echo "local.sh: munged did not start (see $dir/log/munged.log)" >&2; down; exit 1; }

export SLURM_CONF=$conf
slurmctld -D -f "$conf" >>"$dir/log/slurmctld.out" 2>&1 &
echo $! >"$dir/slurmctld.pid"
slurmd -D -N localhost -f "$conf" >>"$dir/log/slurmd.out" 2>&1 &
echo $! >"$dir/slurmd.pid"

# Ready when the node is idle (bounded: 30 s).
for _ in $(seq 300); do
  if [ "$(sinfo -h -n localhost -o %t 2>/dev/null)" = idle ]; then
    echo "slurm up: SLURM_CONF=$conf ($cpus CPUs, partition lab)"
    exit 0
  fi
  sleep 0.1
done
echo "local.sh: the node did not come up idle in 30 s:" >&2
sinfo -N >&2 || true
tail -5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log" >&2 || true
down
exit 1
