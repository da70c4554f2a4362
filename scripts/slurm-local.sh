#!/usr/bin/env bash
# A single-node Slurm on this machine for the cluster test (docs/sweeps.md): installs Debian's
# slurm-wlm and munge when missing, then starts munged (its own key and socket), slurmctld and
# slurmd as root without systemd, everything under one state folder. Prints the environment
# (SLURM_CONF) that sbatch and squeue need; `scripts/slurm-local.sh stop` stops the daemons.
# Usage: scripts/slurm-local.sh [start|stop] [STATE_DIR]     (default STATE_DIR: /tmp/omni-slurm)
set -euo pipefail
action=${1:-start}
state=${2:-/tmp/omni-slurm}

stop() {
  for pid in "$state"/*.pid; do
    [[ -f $pid ]] || continue
    kill "$(cat "$pid")" 2>/dev/null || true
    rm -f "$pid"
  done
}
if [[ $action == stop ]]; then
  stop
  exit 0
fi
[[ $action == start ]] || { echo "usage: $0 [start|stop] [STATE_DIR]" >&2; exit 2; }
[[ $(id -u) -eq 0 ]] || { echo "$0: run it as root (slurmd runs jobs as their users)" >&2; exit 2; }

missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  echo "slurm-local.sh: installing ${missing[*]}" >&2
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

stop
mkdir -p "$state"/{munge,spool,ctld,log}
chmod 700 "$state/munge"
host=$(hostname -s)
cpus=$(nproc)
memory=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 512 ))

# munge: a key of its own, a socket of its own (so a munged already on the machine is not touched).
[[ -f $state/munge/munge.key ]] || mungekey --create --keyfile="$state/munge/munge.key" 2>/dev/null ||
  dd if=/dev/urandom of="$state/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$state/munge/munge.key"
munged --force --key-file="$state/munge/munge.key" --socket="$state/munge/munge.socket" \
  --pid-file="$state/munged.pid" --log-file="$state/log/munged.log" --seed-file="$state/munge/seed"

slurmstepd=$(command -v slurmstepd-wlm || command -v slurmstepd || echo /usr/sbin/slurmstepd-wlm)
cat > "$state/slurm.conf" <<EOF
ClusterName=omnibench
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$state/munge/munge.socket
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmctldPort=46817
SlurmdPort=46818
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmdSpoolDir=$state/spool
StateSaveLocation=$state/ctld
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
# Debian names the step daemon slurmstepd-wlm; slurmd looks for slurmstepd beside itself.
if [[ ! -e /usr/sbin/slurmstepd && -e $slurmstepd ]]; then
  ln -sf "$slurmstepd" /usr/sbin/slurmstepd
fi
export SLURM_CONF=$state/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 60); do
  if sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.5
done
echo "slurm-local.sh: the node did not come up; see $state/log/" >&2
sinfo >&2 || true
tail -20 "$state/log/slurmctld.log" "$state/log/slurmd.log" >&2 || true
exit 1
