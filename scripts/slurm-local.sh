#!/usr/bin/env bash
# A real single-node SLURM cluster on this machine, for the end-to-end test of job arrays
# (and for trying `freeplay sweep --emit-sbatch` without a cluster account).
#
#   scripts/slurm-local.sh run -- COMMAND...   install if needed, start, run COMMAND with
#                                              SLURM_CONF exported, stop the daemons (also
#                                              when COMMAND fails); exit with COMMAND's code
#   scripts/slurm-local.sh start [DIR]         start; prints `export SLURM_CONF=DIR/slurm.conf`
#   scripts/slurm-local.sh stop DIR            stop the daemons started into DIR (by PID)
#   scripts/slurm-local.sh install             apt-get install slurm-wlm munge if missing
#
# Debian's slurm-wlm and munge, no systemd: munged, slurmctld and slurmd are started by
# hand as root, with proctrack/linuxproc and task/none (cgroups fail in containers), no
# accounting, one partition "local" holding this node. The state, spool, logs and pid
# files live in DIR (a new temporary directory by default), so nothing outside DIR is
# changed but munge's key (/etc/munge/munge.key, created when missing) and its run dirs.
set -euo pipefail

die() { echo "slurm-local: $*" >&2; exit 1; }

install() {
  if command -v sbatch >/dev/null && command -v slurmd >/dev/null && command -v munged >/dev/null; then
    return
  fi
  [ "$(id -u)" = 0 ] || die "installing slurm-wlm and munge needs root"
  echo "slurm-local: installing slurm-wlm and munge (Debian packages)" >&2
  local attempt
  for attempt in 1 2 3; do # a transient mirror failure should not fail CI
    if apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
      --no-install-recommends slurm-wlm munge >/dev/null; then
      return
    fi
    echo "slurm-local: apt-get failed (attempt $attempt of 3)" >&2
    sleep 5
  done
  die "could not install slurm-wlm and munge"
}

start_munge() {
  local dir=$1
  if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    return # a munged is already running and working
  fi
  [ -s /etc/munge/munge.key ] || mungekey -c
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown -R munge: /run/munge /var/log/munge /var/lib/munge /etc/munge
  runuser -u munge -- /usr/sbin/munged
  local pid
  for _ in $(seq 50); do
    pid=$(cat /run/munge/munged.pid 2>/dev/null || true)
    [ -n "$pid" ] && munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.1
  done
  munge -n | unmunge | grep -q Success || die "munge does not work (see /var/log/munge/munged.log)"
  echo "$pid" > "$dir/munged.pid" # ours: stopped by `stop`
}

start() {
  local dir=${1:-$(mktemp -d /tmp/slurm-local.XXXXXX)}
  mkdir -p "$dir/ctld" "$dir/spool" "$dir/log"
  install
  start_munge "$dir"
  local host node
  host=$(hostname -s)
  node=$(slurmd -C | head -1)
  [ -n "$node" ] || die "slurmd -C printed nothing"
  cat > "$dir/slurm.conf" <<CONF
ClusterName=local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$dir/ctld
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MaxArraySize=10001
KillWait=5
$node
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld
  slurmd
  for _ in $(seq 120); do
    if sinfo -h -o %T 2>/dev/null | grep -q idle; then
      echo "slurm-local: node $host idle; SLURM_CONF=$SLURM_CONF" >&2
      echo "export SLURM_CONF=$SLURM_CONF"
      return
    fi
    sleep 0.5
  done
  tail -n 20 "$dir/log/"*.log >&2 || true
  stop "$dir"
  die "the node did not become idle within 60 s"
}

stop() {
  local dir=${1:?usage: slurm-local.sh stop DIR}
  local name pid
  for name in slurmd slurmctld munged; do
    pid=$(cat "$dir/$name.pid" 2>/dev/null || true)
    [ -n "$pid" ] || continue
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/$name.pid"
  done
  echo "slurm-local: stopped the daemons of $dir" >&2
}

run() {
  [ "${1:-}" = "--" ] && shift
  [ $# -gt 0 ] || die "usage: slurm-local.sh run -- COMMAND..."
  RUN_DIR=$(mktemp -d /tmp/slurm-local.XXXXXX)
  # Stop the daemons whatever happens from here on (failure, interrupt); RUN_DIR is global
  # because the trap runs after this function has returned.
  trap 'stop "$RUN_DIR"' EXIT
  trap 'exit 130' INT TERM
  start "$RUN_DIR" >/dev/null
  export SLURM_CONF="$RUN_DIR/slurm.conf"
  local code=0
  "$@" || code=$?
  if [ "$code" != 0 ]; then
    echo "slurm-local: command failed ($code); SLURM logs:" >&2
    tail -n 15 "$RUN_DIR/log/"*.log >&2 || true
  fi
  return "$code"
}

case "${1:-}" in
  install) install ;;
  start) shift; start "$@" ;;
  stop) shift; stop "$@" ;;
  run) shift; run "$@" ;;
  *) sed -n '2,16p' "$0"; exit 2 ;;
esac
