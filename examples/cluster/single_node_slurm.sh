#!/bin/bash
# A single-node Slurm cluster on this machine, to try the job-array recipe of README.md:
# munge, MariaDB + slurmdbd (sacct needs the accounting database: Slurm 22.05 has no
# accounting_storage/filetxt), slurmctld and slurmd, all started as plain daemons (no systemd
# needed, so it also works in a container). Idempotent: what is installed, configured or
# running already is left as it is. Run as root on Debian 12 (Slurm 22.05).
#
#   examples/cluster/single_node_slurm.sh            install, configure, start; wait for the node
#   examples/cluster/single_node_slurm.sh --demo     the same, then slurm/demo.sh (a sharded
#                                                    sweep against the unsharded run)
#   examples/cluster/single_node_slurm.sh status     what runs
#   examples/cluster/single_node_slurm.sh stop       stop the daemons (configs and the job
#                                                    database stay; start again at will)
#
# Environment: CLUSTER (default forcelab), SLURM_DB_PASS (default: a random one, kept in
# slurmdbd.conf); for --demo see slurm/demo.sh.
set -euo pipefail

CLUSTER=${CLUSTER:-forcelab}
NODE=$(hostname -s)
CONF=/etc/slurm
RUN=/run/slurm
LOG=/var/log/slurm
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)

say() { echo "== $*"; }

# A daemon is running when its pid file names a live process.
running() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

# Waits up to $1 seconds for the command after it to succeed.
wait_for() {
  local seconds=$1
  shift
  for _ in $(seq "$seconds"); do
    if "$@" >/dev/null 2>&1; then return 0; fi
    sleep 1
  done
  "$@"
}

install_packages() {
  local missing=()
  for p in slurm-wlm slurmdbd munge mariadb-server; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ "${#missing[@]}" -gt 0 ]; then
    say "installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq "${missing[@]}"
  fi
}

# Writes $2 to the file $1 (mode $3, owner $4) when it differs; returns 0 when it changed.
put() {
  local file=$1 text=$2 mode=$3 owner=$4
  if [ -f "$file" ] && [ "$(cat "$file")" = "$text" ]; then return 1; fi
  printf '%s\n' "$text" >"$file.new"
  chmod "$mode" "$file.new"
  chown "$owner" "$file.new"
  mv "$file.new" "$file"
  say "wrote $file"
}

start_munge() {
  if [ ! -s /etc/munge/munge.key ]; then
    say "creating /etc/munge/munge.key"
    mungekey --create --keyfile=/etc/munge/munge.key
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 0400 /etc/munge/munge.key
  install -d -o munge -g munge -m 0755 /run/munge
  if ! running /run/munge/munged.pid; then
    say "starting munged"
    runuser -u munge -- /usr/sbin/munged
  fi
  wait_for 10 sh -c 'munge -n | unmunge'
}

start_mariadb() {
  install -d -o mysql -g mysql -m 0755 /run/mysqld
  if ! mariadb-admin ping >/dev/null 2>&1; then
    say "starting mariadbd"
    setsid mariadbd-safe --user=mysql --pid-file=/run/mysqld/mysqld.pid >/dev/null 2>&1 </dev/null &
    wait_for 30 mariadb-admin ping
  fi
}

configure() {
  install -d -o slurm -g slurm -m 0755 "$RUN" "$LOG" /var/lib/slurm/slurmctld /var/lib/slurm/slurmd
  local pass
  if [ -f "$CONF/slurmdbd.conf" ] && grep -q '^StoragePass=' "$CONF/slurmdbd.conf"; then
    pass=$(sed -n 's/^StoragePass=//p' "$CONF/slurmdbd.conf")
  else
    pass=${SLURM_DB_PASS:-$(head -c 18 /dev/urandom | base64 | tr -d '/+=')}
  fi
  # Root reaches MariaDB through its Unix socket (Debian's default).
  mariadb -u root <<SQL
CREATE DATABASE IF NOT EXISTS slurm_acct_db;
CREATE USER IF NOT EXISTS 'slurm'@'localhost' IDENTIFIED BY '$pass';
ALTER USER 'slurm'@'localhost' IDENTIFIED BY '$pass';
GRANT ALL ON slurm_acct_db.* TO 'slurm'@'localhost';
SQL
  DBD_CHANGED=0
  put "$CONF/slurmdbd.conf" "# Written by examples/cluster/single_node_slurm.sh
AuthType=auth/munge
DbdHost=localhost
SlurmUser=slurm
LogFile=$LOG/slurmdbd.log
PidFile=$RUN/slurmdbd.pid
StorageType=accounting_storage/mysql
StorageHost=localhost
StorageUser=slurm
StoragePass=$pass
StorageLoc=slurm_acct_db" 0600 slurm:slurm && DBD_CHANGED=1
  # The node as slurmd sees it (CPUs, sockets, cores, threads, RealMemory), its first line.
  local node
  node=$(slurmd -C | head -n 1)
  SLURM_CHANGED=0
  put "$CONF/slurm.conf" "# Written by examples/cluster/single_node_slurm.sh: one node, $NODE, controller and compute.
ClusterName=$CLUSTER
SlurmctldHost=$NODE
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=/var/lib/slurm/slurmctld
SlurmdSpoolDir=/var/lib/slurm/slurmd
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=$LOG/slurmctld.log
SlurmdLogFile=$LOG/slurmd.log
MailProg=/bin/true
MpiDefault=none
ReturnToService=2
# No cgroups: works in containers; processes are tracked through /proc.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=30
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=localhost
$node State=UNKNOWN
PartitionName=debug Nodes=$NODE Default=YES MaxTime=INFINITE State=UP" 0644 root:root && SLURM_CHANGED=1
  return 0
}

start_slurm() {
  if running "$RUN/slurmdbd.pid" && [ "$DBD_CHANGED" = 1 ]; then stop_one slurmdbd; fi
  if ! running "$RUN/slurmdbd.pid"; then
    say "starting slurmdbd"
    slurmdbd
  fi
  wait_for 30 sacctmgr -n list cluster
  if ! sacctmgr -n -P list cluster format=cluster | grep -qx "$CLUSTER"; then
    sacctmgr -i add cluster "$CLUSTER"
  fi
  if [ "$SLURM_CHANGED" = 1 ]; then
    stop_one slurmd
    stop_one slurmctld
  fi
  if ! running "$RUN/slurmctld.pid"; then
    say "starting slurmctld"
    slurmctld
  fi
  wait_for 30 scontrol ping
  if ! running "$RUN/slurmd.pid"; then
    say "starting slurmd"
    slurmd
  fi
  say "waiting for $NODE to be idle"
  local state=
  for _ in $(seq 60); do
    state=$(sinfo -h -n "$NODE" -o %T 2>/dev/null || true)
    case "$state" in idle | mixed | allocated) break ;; esac
    sleep 1
  done
  case "$state" in
    idle | mixed | allocated) ;;
    *)
      echo "error: node $NODE is '$state'; see $LOG/slurmd.log and $LOG/slurmctld.log" >&2
      exit 1
      ;;
  esac
  sinfo
}

# Stops one daemon by its pid file and waits for it to end.
stop_one() {
  local pidfile=$RUN/$1.pid
  [ "$1" = munged ] && pidfile=/run/munge/munged.pid
  if running "$pidfile"; then
    local pid
    pid=$(cat "$pidfile")
    say "stopping $1 ($pid)"
    kill "$pid"
    for _ in $(seq 30); do kill -0 "$pid" 2>/dev/null || return 0; sleep 1; done
    echo "warning: $1 ($pid) still runs" >&2
  fi
}

stop_all() {
  stop_one slurmd
  stop_one slurmctld
  stop_one slurmdbd
  if mariadb-admin ping >/dev/null 2>&1; then
    say "stopping mariadbd"
    mariadb-admin shutdown
  fi
  stop_one munged
}

status() {
  for d in munged slurmdbd slurmctld slurmd; do
    local pidfile=$RUN/$d.pid
    [ "$d" = munged ] && pidfile=/run/munge/munged.pid
    if running "$pidfile"; then echo "$d: running ($(cat "$pidfile"))"; else echo "$d: stopped"; fi
  done
  if mariadb-admin ping >/dev/null 2>&1; then echo "mariadbd: running"; else echo "mariadbd: stopped"; fi
  if running "$RUN/slurmctld.pid"; then sinfo; squeue; fi
}

[ "$(id -u)" = 0 ] || { echo "error: run as root" >&2; exit 1; }
case "${1:-start}" in
  start | --demo)
    install_packages
    start_munge
    start_mariadb
    configure
    start_slurm
    if [ "${1:-}" = --demo ]; then "$here/slurm/demo.sh"; fi
    ;;
  stop) stop_all ;;
  status) status ;;
  *)
    echo "usage: $0 [start | --demo | status | stop]" >&2
    exit 2
    ;;
esac
