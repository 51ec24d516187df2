#!/usr/bin/env bash
# Runs the job array that `interphase sweep --emit slurm` writes on a single-node Slurm started
# here (Debian's slurm-wlm with munge, on loopback), then `interphase sweep --collect`, and
# checks that every case finished. Needs root (slurmd runs jobs as their owner) and the
# slurm-wlm and munge packages (tools/install-deps installs them); without them it reports
# itself skipped (exit status 77).
#
# Usage: run_emitted_sweep.sh PATH/TO/interphase
set -euo pipefail

interphase=$1
skip() { echo "SKIPPED: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root to start slurmd"
for tool in munged slurmctld slurmd sbatch sinfo; do
  command -v "$tool" >/dev/null 2>&1 || [ -x "/usr/sbin/$tool" ] || skip "$tool not installed (apt-get install slurm-wlm munge)"
done
export PATH="$PATH:/usr/sbin"

work=$(mktemp -d /tmp/interphase-slurm-XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

# munge: the authentication Slurm uses; one daemon serves everybody on the machine.
if ! munge -n >/dev/null 2>&1; then
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  [ -s /etc/munge/munge.key ] || { mkdir -p /etc/munge; dd if=/dev/urandom of=/etc/munge/munge.key bs=128 count=1 2>/dev/null; chmod 400 /etc/munge/munge.key; }
  munged --force
  for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.1; done
fi

node=$(hostname -s)
port=$((20000 + RANDOM % 20000))
mkdir -p "$work/state" "$work/spool"
cat > "$work/slurm.conf" <<CONF
ClusterName=interphase-test
SlurmctldHost=${node}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=${node} NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=${node} Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$work/slurm.conf"
slurmctld -D -i >/dev/null 2>&1 & pids+=($!)
slurmd -D >/dev/null 2>&1 & pids+=($!)
for _ in $(seq 100); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T | grep -q idle || { tail -20 "$work/slurmctld.log" "$work/slurmd.log"; echo "FAILED: the node did not come up"; exit 1; }

# Two tiny interface shear cases (tests/cli/tiny-shear.toml).
cp "$(dirname "${BASH_SOURCE[0]}")/../cli/tiny-shear.toml" "$work/shear.toml"
cat > "$work/sweep.toml" <<'TOML'
[sweep]
base = "shear.toml"
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 1.0]
TOML
"$interphase" sweep "$work/sweep.toml" --out "$work/out" --emit slurm
sbatch --wait "$work/out/slurm/sweep.sbatch"
"$interphase" sweep --collect "$work/out" --no-figures
cat "$work/out/summary.csv"
finished=$(grep -c ',finished,' "$work/out/summary.csv" || true)
if [ "$finished" != 2 ]; then
  cat "$work"/out/slurm/*.out
  echo "FAILED: $finished of 2 cases finished under Slurm"
  exit 1
fi
echo "PASSED: both array tasks ran their case under Slurm and --collect gathered them"
