#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for the tests: munged with a
# generated key, slurmctld and slurmd in the foreground (as background
# jobs of this script's caller), everything under DIR.
#
#   one_node_slurm.sh start DIR   # prints SLURM_CONF=DIR/slurm.conf once the node is idle
#   one_node_slurm.sh stop DIR    # stops all three (also after a failed start)
#
# Needs root (slurmd) and Debian's munge, slurmctld, slurmd and slurm-client.
set -euo pipefail
cmd="${1:?usage: one_node_slurm.sh start|stop DIR}"
dir="${2:?usage: one_node_slurm.sh start|stop DIR}"

stop() {
  for d in slurmd slurmctld munged; do
    if [[ -f "$dir/$d.pid" ]]; then
      kill "$(cat "$dir/$d.pid")" 2>/dev/null || true
    fi
  done
  for d in slurmd slurmctld munged; do
    for _ in $(seq 50); do
      [[ -f "$dir/$d.pid" ]] && kill -0 "$(cat "$dir/$d.pid")" 2>/dev/null || break
      sleep 0.1
    done
    rm -f "$dir/$d.pid"
  done
}

free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

start() {
  for tool in munged slurmctld slurmd sinfo sbatch; do
    command -v "$tool" >/dev/null || { echo "one_node_slurm: $tool is missing (deploy/setup.sh installs it)" >&2; exit 2; }
  done
  [[ $(id -u) -eq 0 ]] || { echo "one_node_slurm: slurmd needs root" >&2; exit 2; }
  mkdir -p "$dir/state" "$dir/spool"
  chmod 755 "$dir"
  dd if=/dev/urandom of="$dir/munge.key" bs=1024 count=1 status=none
  chmod 600 "$dir/munge.key"
  munged -F -f --socket="$dir/munge.socket" --key-file="$dir/munge.key" --pid-file="$dir/munged.pid" \
    --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" >"$dir/munged.out" 2>&1 &
  local cpus
  cpus=$(nproc)
  cat >"$dir/slurm.conf" <<EOF
ClusterName=vil-test
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
AuthType=auth/munge
AuthInfo=socket=$dir/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
ReturnToService=2
NodeName=vilnode NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=vil Nodes=vilnode Default=YES MaxTime=INFINITE State=UP
EOF
  for _ in $(seq 50); do [[ -S "$dir/munge.socket" ]] && break; sleep 0.1; done
  export SLURM_CONF="$dir/slurm.conf"
  slurmctld -D -i -f "$SLURM_CONF" >"$dir/slurmctld.out" 2>&1 &
  slurmd -D -N vilnode -f "$SLURM_CONF" >"$dir/slurmd.out" 2>&1 &
  for _ in $(seq 150); do
    if sinfo -h -o %T 2>/dev/null | grep -q idle; then
      echo "SLURM_CONF=$SLURM_CONF"
      return 0
    fi
    sleep 0.2
  done
  echo "one_node_slurm: the node did not come up idle within 30 s" >&2
  tail -n 5 "$dir"/*.out "$dir"/*.log >&2 || true
  stop
  exit 1
}

case "$cmd" in
  start) start ;;
  stop) stop ;;
  *) echo "usage: one_node_slurm.sh start|stop DIR" >&2; exit 2 ;;
esac
