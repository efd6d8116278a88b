#!/bin/bash
# A Monte Carlo campaign through Slurm (docs/monte-carlo.md §7): starts munged, slurmctld and
# slurmd for one node (this host) with everything under WORK_DIR, submits the campaign as a
# 3-task array of scripts/monte_carlo.sbatch, merges the shards and compares the merged summary
# with the unsharded run's, byte for byte. Every daemon is stopped by its PID at the end, also on
# failure. Exit 77 (ctest: skipped) when Slurm or MUNGE is not installed (Debian: slurm-wlm
# munge).
#
#   slurm_campaign.sh MONTE_CARLO SBATCH_SCRIPT WORK_DIR
set -u
if [[ $# -ne 3 ]]; then
  echo "usage: slurm_campaign.sh MONTE_CARLO SBATCH_SCRIPT WORK_DIR" >&2
  exit 2
fi
mc=$1
sbatch_script=$2
work=$3
export PATH="$PATH:/usr/sbin:/sbin"

skip() {
  echo "SKIPPED: $* (Debian: apt-get install slurm-wlm munge)"
  exit 77
}
for cmd in munged slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$cmd" >/dev/null 2>&1 || skip "'$cmd' is not installed"
done

fail() {
  echo "FAILED: $*"
  for log in "$work"/slurmctld.log "$work"/slurmd.log "$work"/munge/munged.log "$work"/out/slurm-*.out; do
    [[ -f "$log" ]] || continue
    echo "---- $log (last 15 lines)"
    tail -n 15 "$log"
  done
  exit 1
}

rm -rf "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/out" || fail "cannot create $work"
chmod 700 "$work/munge"

munged_pid=""
slurmctld_pid=""
slurmd_pid=""
job_id=""
cleanup() {
  if [[ -n "$job_id" ]]; then scancel "$job_id" >/dev/null 2>&1; fi
  for pid in $slurmd_pid $slurmctld_pid $munged_pid; do
    kill "$pid" 2>/dev/null
  done
  for pid in $slurmd_pid $slurmctld_pid $munged_pid; do
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
}
trap cleanup EXIT
trap 'exit 1' INT TERM

t0=$(date +%s%N)
elapsed() { awk -v a="$t0" -v b="$(date +%s%N)" 'BEGIN { printf "%.1f", (b - a) / 1e9 }'; }

# --- MUNGE: a key of our own and a socket in WORK_DIR (munged refuses root without --force).
key="$work/munge/munge.key"
if command -v mungekey >/dev/null 2>&1; then
  mungekey --create --keyfile="$key" >/dev/null 2>&1 || fail "mungekey failed"
else
  dd if=/dev/urandom of="$key" bs=1024 count=1 status=none || fail "cannot write the MUNGE key"
fi
chmod 400 "$key"
socket="$work/munge/munge.socket"
munged --foreground --force --key-file="$key" --socket="$socket" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munged.seed" >"$work/munge/munged.out" 2>&1 &
munged_pid=$!
for _ in $(seq 50); do
  [[ -S "$socket" ]] && break
  sleep 0.1
done
[[ -S "$socket" ]] || fail "munged did not create its socket"

# --- Slurm: one node, this host, everything under WORK_DIR.
host=$(hostname -s)
cpus=$(nproc)
free_port() {
  local p
  for _ in $(seq 100); do
    p=$((20000 + RANDOM % 30000))
    if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
      echo "$p"
      return
    fi
  done
  echo 0
}
ctld_port=$(free_port)
slurmd_port=$(free_port)
while [[ "$slurmd_port" == "$ctld_port" ]]; do slurmd_port=$(free_port); done
export SLURM_CONF="$work/slurm.conf"
cat >"$SLURM_CONF" <<EOF
ClusterName=quadctltest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
SlurmdParameters=config_overrides
ReturnToService=2
MinJobAge=300
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=quadctl Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -c -f "$SLURM_CONF" >"$work/slurmctld.out" 2>&1 &
slurmctld_pid=$!
slurmd -D -f "$SLURM_CONF" >"$work/slurmd.out" 2>&1 &
slurmd_pid=$!
state=""
for _ in $(seq 150); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null)
  [[ "$state" == idle ]] && break
  kill -0 "$slurmctld_pid" 2>/dev/null || fail "slurmctld exited"
  kill -0 "$slurmd_pid" 2>/dev/null || fail "slurmd exited"
  sleep 0.2
done
[[ "$state" == idle ]] || fail "node $host is '$state', not idle, after 30 s"
echo "slurm: node $host idle after $(elapsed) s"

# --- The campaign: unsharded here, then as a 3-task array through Slurm.
campaign=(--runs 24 --seed 11 --controllers st-backstepping,saa-pd --duration 2
  --mass-error uniform:-0.3,0.3 --latency uniform:0,6 --noise uniform:0,1
  --initial-attitude-offset normal:0,10)
"$mc" "${campaign[@]}" --threads 2 --jsonl "$work/unsharded.jsonl" \
  --summary "$work/unsharded.summary.json" || fail "the unsharded run failed"

submitted=$(MONTE_CARLO="$mc" sbatch --parsable --array=1-3 --chdir="$work/out" \
  --output="$work/out/slurm-%A_%a.out" "$sbatch_script" "$work/out" "${campaign[@]}") ||
  fail "sbatch failed"
job_id=${submitted%%;*}
echo "slurm: submitted array job $job_id"
done_ok=""
for _ in $(seq 200); do
  # Pending or running tasks of the array; none left means every task ended.
  if [[ -z "$(squeue -h -j "$job_id" -o %i 2>/dev/null)" ]]; then
    done_ok=yes
    break
  fi
  sleep 0.2
done
[[ -n "$done_ok" ]] || fail "the array job $job_id did not finish in 40 s"
for k in 1 2 3; do
  line=$(scontrol -o show job "${job_id}_$k" 2>/dev/null)
  [[ "$line" == *"JobState=COMPLETED"* && "$line" == *"ExitCode=0:0"* ]] ||
    fail "task $k did not complete: ${line:-no record}"
done
job_id=""
echo "slurm: 3 tasks completed after $(elapsed) s"

"$mc" merge "$work"/out/shard-*-of-3.jsonl --summary "$work/merged.summary.json" ||
  fail "merge failed"
cmp "$work/unsharded.summary.json" "$work/merged.summary.json" ||
  fail "the merged summary differs from the unsharded one"
echo "PASSED: the merged summary of the 3 Slurm shards equals the unsharded one ($(elapsed) s)"
