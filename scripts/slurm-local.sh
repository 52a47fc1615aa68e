#!/usr/bin/env bash
# A real, single-node Slurm on this machine, for the Slurm executor's tests
# and for trying `ft4cal sweep --executor slurm` without a cluster.
#
#   scripts/slurm-local.sh start    install slurm-wlm and munge (Debian), write
#                                   /etc/slurm/slurm.conf for one node `localhost`
#                                   (CPUs and memory from `slurmd -C`, no
#                                   accounting), start munged, slurmctld and
#                                   slurmd without systemd, wait for the node
#                                   to be idle
#   scripts/slurm-local.sh stop     stop the three daemons
#   scripts/slurm-local.sh status   `sinfo` of the cluster, exit 1 when it is down
#
# Needs root (or sudo). Idempotent: `start` on a running cluster only checks
# it. It never overwrites a slurm.conf it did not write (a machine that is
# part of a real cluster keeps its own).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

conf=/etc/slurm/slurm.conf
marker="# written by ft4cal scripts/slurm-local.sh"
state=/var/lib/ft4cal-slurm
sudo=""; [[ $(id -u) -eq 0 ]] || sudo="sudo"

# The node answers: idle, mixed or allocated, without the `*` of a node
# whose slurmd does not respond.
up() { sinfo -h -n localhost -o %t 2>/dev/null | grep -Eqx '(idle|mix|alloc)'; }
alive() { [[ -s $1 ]] && [[ -d /proc/$(cat "$1") ]]; }

write_conf() {
  if [[ -e $conf ]] && ! grep -qF "$marker" "$conf"; then
    echo "slurm-local.sh: $conf exists and was not written by this script; not touching it" >&2
    exit 1
  fi
  # slurmd -C prints this node's hardware as a NodeName line.
  local hw cpus mem
  hw=$(slurmd -C | head -1)
  cpus=$(sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' <<<"$hw")
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$hw")
  $sudo mkdir -p "$state/ctld" "$state/d" /var/log/slurm
  $sudo tee "$conf" >/dev/null <<EOF
$marker
# One node, localhost, no accounting, no cgroups: a test cluster.
ClusterName=ft4cal-local
SlurmctldHost=localhost
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
ReturnToService=2
# Ended jobs stay visible to squeue (-t all) for 10 minutes.
MinJobAge=600
SlurmdTimeout=300
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
  scripts/apt-ensure.sh slurm-wlm munge
  if up; then
    echo "slurm-local.sh: the cluster is up" >&2
    return
  fi
  write_conf
  $sudo mkdir -p /run/munge
  $sudo chown munge:munge /run/munge
  if ! munge -n </dev/null >/dev/null 2>&1; then
    $sudo runuser -u munge -- /usr/sbin/munged
    $sudo touch "$state/munged-started"
  fi
  alive "$state/slurmctld.pid" || $sudo slurmctld
  alive "$state/slurmd.pid" || $sudo slurmd -N localhost
  for _ in $(seq 1 60); do
    if up; then
      echo "slurm-local.sh: the cluster is up" >&2
      sinfo >&2
      return
    fi
    # A node left DOWN by an earlier stop comes back when told.
    $sudo scontrol update nodename=localhost state=resume >/dev/null 2>&1 || true
    sleep 1
  done
  echo "slurm-local.sh: the node did not become idle in 60 s; see /var/log/slurm/" >&2
  sinfo -N -l >&2 || true
  exit 1
}

stop() {
  if [[ -e $conf ]] && ! grep -qF "$marker" "$conf"; then
    echo "slurm-local.sh: $conf was not written by this script; not stopping a cluster it did not start" >&2
    exit 1
  fi
  local pid
  for f in slurmd slurmctld; do
    if alive "$state/$f.pid"; then
      pid=$(cat "$state/$f.pid")
      $sudo kill "$pid"
      for _ in $(seq 1 20); do [[ -d /proc/$pid ]] || break; sleep 0.5; done
    fi
  done
  # munged only when this script started it (another service may need it).
  if [[ -e $state/munged-started ]] && alive /run/munge/munged.pid; then
    $sudo kill "$(cat /run/munge/munged.pid)"
    $sudo rm -f "$state/munged-started"
  fi
  echo "slurm-local.sh: stopped" >&2
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) up && sinfo ;;
  *) echo "usage: scripts/slurm-local.sh start|stop|status" >&2; exit 2 ;;
esac
