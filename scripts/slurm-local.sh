#!/bin/bash
# A one-node Slurm cluster on this machine, for trying and testing `gnssguard run --executor slurm`.
#
#   bash scripts/slurm-local.sh start    # install slurm-wlm and munge if missing, start munged, slurmctld, slurmd
#   bash scripts/slurm-local.sh status   # what runs, and sinfo
#   bash scripts/slurm-local.sh stop     # stop the daemons this script started, by their pid files
#
# The node is this machine (short host name, the cores and memory `slurmd -C` finds), one default
# partition "local", no accounting database (so `sacct` does not answer; gnssguard does not need
# it), state, spool and logs in $GNSSGUARD_SLURM_DIR (default /tmp/gnssguard-slurm). The
# configuration is written to /etc/slurm/slurm.conf, where sbatch and squeue look for it, unless a
# slurm.conf that this script did not write is there already; `stop` removes the one it wrote.
# Needs root (the daemons run as root, munged as the munge user). Debian 12: slurm-wlm 22.05.
set -euo pipefail

STATE_DIR=${GNSSGUARD_SLURM_DIR:-/tmp/gnssguard-slurm}
CONF=/etc/slurm/slurm.conf
MARK="# written by gnssguard scripts/slurm-local.sh"
MUNGE_PID=/run/munge/munged.pid

say() { echo "slurm-local: $*"; }
die() { echo "slurm-local: error: $*" >&2; exit 1; }

install_missing() {
  if command -v slurmctld > /dev/null && command -v slurmd > /dev/null && command -v sbatch > /dev/null \
     && command -v munged > /dev/null; then
    return
  fi
  say "installing slurm-wlm and munge (apt-get)"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq > /dev/null
  apt-get install -y -qq --no-install-recommends slurm-wlm munge > "$STATE_DIR/apt.log" 2>&1 \
    || { cat "$STATE_DIR/apt.log"; die "apt-get install slurm-wlm munge failed"; }
}

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2> /dev/null; }

start_munge() {
  if pid_alive "$MUNGE_PID"; then
    say "munged already running (pid $(cat $MUNGE_PID)); using it"
    return
  fi
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  [ -f /etc/munge/munge.key ] || { /usr/sbin/mungekey --create 2> /dev/null || /usr/sbin/create-munge-key -f; }
  chown -R munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge
  chmod 0755 /run/munge
  runuser -u munge -- /usr/sbin/munged
  touch "$STATE_DIR/munged.ours"
  munge -n | unmunge > /dev/null || die "munge does not work (see /var/log/munge/munged.log)"
}

write_config() {
  if [ -f "$CONF" ] && ! grep -qF "$MARK" "$CONF"; then
    die "$CONF exists and was not written by this script; not touching it"
  fi
  local node host
  host=$(hostname -s)
  # slurmd -C prints this machine as a NodeName line (CPUs, sockets, cores, threads, RealMemory).
  node=$(slurmd -C | head -n 1)
  mkdir -p /etc/slurm "$STATE_DIR"/{state,spool,log}
  cat > "$CONF" <<EOF
$MARK; state in $STATE_DIR
ClusterName=gnssguard-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$STATE_DIR/state
SlurmdSpoolDir=$STATE_DIR/spool
SlurmctldPidFile=$STATE_DIR/slurmctld.pid
SlurmdPidFile=$STATE_DIR/slurmd.pid
SlurmctldLogFile=$STATE_DIR/log/slurmctld.log
SlurmdLogFile=$STATE_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$STATE_DIR/log/jobcomp.txt
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
# Start a job as soon as the one it waits for ends (defaults wait up to 3 s): tests chain many short jobs.
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
ReturnToService=2
MaxArraySize=10001
$node State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

wait_idle() {
  for _ in $(seq 1 60); do
    if sinfo -h -o %t 2> /dev/null | grep -qE '^(idle|mix|alloc)'; then return; fi
    sleep 0.5
  done
  die "the node did not come up within 30 s; see $STATE_DIR/log/slurmctld.log and slurmd.log"
}

start() {
  [ "$(id -u)" = 0 ] || die "needs root (the Slurm daemons run as root)"
  mkdir -p "$STATE_DIR"
  install_missing
  if pid_alive "$STATE_DIR/slurmctld.pid" && pid_alive "$STATE_DIR/slurmd.pid"; then
    say "already running"; wait_idle; return
  fi
  start_munge
  write_config
  pid_alive "$STATE_DIR/slurmctld.pid" || slurmctld -f "$CONF"
  pid_alive "$STATE_DIR/slurmd.pid" || slurmd -f "$CONF"
  wait_idle
  say "up: node $(hostname -s), partition local; config $CONF, state and logs in $STATE_DIR"
}

stop_pid_file() {
  local file=$1 name=$2
  if ! pid_alive "$file"; then rm -f "$file"; return; fi
  local pid
  pid=$(cat "$file")
  kill "$pid"
  for _ in $(seq 1 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
  if kill -0 "$pid" 2> /dev/null; then kill -9 "$pid"; fi
  rm -f "$file"
  say "stopped $name (pid $pid)"
}

stop() {
  # Jobs still queued or running on this cluster are ours (it is this script's): cancel them so that
  # no job step outlives slurmd.
  if pid_alive "$STATE_DIR/slurmctld.pid" && [ -n "$(squeue -h -o %i 2> /dev/null)" ]; then
    scancel --quiet --user="$(id -un)" || true
    for _ in $(seq 1 100); do [ -z "$(squeue -h -o %i 2> /dev/null)" ] && break; sleep 0.1; done
  fi
  stop_pid_file "$STATE_DIR/slurmd.pid" slurmd
  stop_pid_file "$STATE_DIR/slurmctld.pid" slurmctld
  if [ -f "$STATE_DIR/munged.ours" ]; then
    stop_pid_file "$MUNGE_PID" munged
    rm -f "$STATE_DIR/munged.ours"
  fi
  if [ -f "$CONF" ] && grep -qF "$MARK" "$CONF"; then rm -f "$CONF"; fi
}

status() {
  local name
  for name in slurmctld slurmd; do
    if pid_alive "$STATE_DIR/$name.pid"; then say "$name running (pid $(cat "$STATE_DIR/$name.pid"))"
    else say "$name not running"; fi
  done
  if pid_alive "$MUNGE_PID"; then say "munged running (pid $(cat $MUNGE_PID))"; else say "munged not running"; fi
  if pid_alive "$STATE_DIR/slurmctld.pid"; then sinfo; fi
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
