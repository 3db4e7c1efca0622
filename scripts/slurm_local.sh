#!/usr/bin/env bash
# A one-node Slurm on this machine, for testing sweeps as job arrays (see
# ../shared/PLATFORM.md). Everything lives in STATE_DIR (default /tmp/sinew-slurm):
# its own munge key, socket and daemon, its own slurm.conf, state, spool and logs;
# nothing in /etc is touched and no service is enabled. Needs root and the Debian 12
# packages slurmctld, slurmd, slurm-client and munge (scripts/setup.sh installs them).
#
#   scripts/slurm_local.sh start [STATE_DIR]   start munged, slurmctld, slurmd; wait until the node is idle;
#                                              prints the line to eval for the clients (export SLURM_CONF=...)
#   scripts/slurm_local.sh stop [STATE_DIR]    stop the three daemons by their pid files (TERM, then KILL)
#   scripts/slurm_local.sh env [STATE_DIR]     prints export SLURM_CONF=...
#
# The daemons' ports are the first free pair from 6817/6818 upwards (another Slurm on
# this machine keeps its own). Exit codes: 0 done, 1 failed (with the reason on stderr).
set -euo pipefail

cmd="${1:-}"
state="${2:-/tmp/sinew-slurm}"
state="$(mkdir -p "$state" && cd "$state" && pwd)"
conf="$state/slurm.conf"

die() { echo "slurm_local: error: $*" >&2; exit 1; }

# stops the process in pid file $1 if it is the daemon named $2 (never anything else)
stop_pid() {
  local file="$1" name="$2" pid
  [ -f "$file" ] || return 0
  pid="$(tr -dc '0-9' < "$file")"
  rm -f "$file"
  [ -n "$pid" ] || return 0
  if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" != "$name" ]; then return 0; fi
  kill -TERM "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do
    [ -d "/proc/$pid" ] || { echo "slurm_local: stopped $name (pid $pid)"; return 0; }
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null || true
  echo "slurm_local: killed $name (pid $pid) after 10 s"
}

port_busy() { (exec 3<> "/dev/tcp/127.0.0.1/$1") 2> /dev/null; }

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local seconds="$1" what="$2"
  shift 2
  for _ in $(seq $((seconds * 10))); do
    if "$@" > /dev/null 2>&1; then return 0; fi
    sleep 0.1
  done
  die "$what did not happen within $seconds s (logs in $state/log)"
}

node_idle() { [ "$(SLURM_CONF="$conf" sinfo -h -N -o %T 2> /dev/null | head -1)" = idle ]; }

case "$cmd" in
  start)
    [ "$(id -u)" -eq 0 ] || die "needs root (munged runs as user munge, slurmd as root)"
    for p in munged slurmctld slurmd sbatch sinfo squeue; do
      command -v "$p" > /dev/null || die "$p not found: install slurmctld, slurmd, slurm-client and munge (scripts/setup.sh)"
    done
    id munge > /dev/null 2>&1 || die "no user munge: install the munge package (scripts/setup.sh)"
    if [ -f "$state/munged.pid" ] || [ -f "$state/slurmctld.pid" ]; then
      die "$state already has daemons (pid files); run: $0 stop $state"
    fi
    mkdir -p "$state/munge" "$state/ctld" "$state/spool" "$state/log"
    chmod 755 "$state"
    chown munge:munge "$state/munge"
    chmod 755 "$state/munge"  # munged: the socket's folder must be searchable by all
    if [ ! -f "$state/munge/munge.key" ]; then
      dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
    fi
    chown munge:munge "$state/munge/munge.key"
    chmod 400 "$state/munge/munge.key"
    socket="$state/munge/munge.socket"
    runuser -u munge -- munged --socket="$socket" --key-file="$state/munge/munge.key" \
      --pid-file="$state/munge/munged.pid" --log-file="$state/munge/munged.log" --seed-file="$state/munge/munged.seed" \
      || die "munged did not start (see $state/munge/munged.log)"
    wait_for 10 "munged's pid file" test -s "$state/munge/munged.pid"
    cp "$state/munge/munged.pid" "$state/munged.pid"
    wait_for 10 "munged's socket" test -S "$socket"

    ctld_port=6817
    while port_busy "$ctld_port" || port_busy $((ctld_port + 1)); do
      ctld_port=$((ctld_port + 2))
      [ "$ctld_port" -lt 6917 ] || die "no free port pair between 6817 and 6917"
    done
    host="$(hostname -s)"
    cpus="$(nproc)"
    memory=$(($(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) * 9 / 10))
    cat > "$conf" << EOF
# a one-node Slurm for Sinew's tests (scripts/slurm_local.sh)
ClusterName=sinew-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$((ctld_port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/spool
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
    slurmctld -f "$conf" || die "slurmctld did not start (see $state/log/slurmctld.log)"
    wait_for 15 "slurmctld's pid file" test -s "$state/slurmctld.pid"
    slurmd -f "$conf" || die "slurmd did not start (see $state/log/slurmd.log)"
    wait_for 15 "slurmd's pid file" test -s "$state/slurmd.pid"
    wait_for 30 "the node turning idle (sinfo)" node_idle
    echo "slurm_local: one-node Slurm up on $host (ports $ctld_port, $((ctld_port + 1))); clients need:" >&2
    echo "export SLURM_CONF=$conf"
    ;;
  stop)
    # the reverse order: the node, the controller, munge
    stop_pid "$state/slurmd.pid" slurmd
    stop_pid "$state/slurmctld.pid" slurmctld
    stop_pid "$state/munged.pid" munged
    rm -f "$state/munge/munged.pid"
    ;;
  env)
    [ -f "$conf" ] || die "no $conf: start it first"
    echo "export SLURM_CONF=$conf"
    ;;
  *)
    echo "usage: $0 start|stop|env [STATE_DIR]" >&2
    exit 2
    ;;
esac
