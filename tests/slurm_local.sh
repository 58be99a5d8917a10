# A single-node Slurm on localhost for tests and benchmarks (sourced). No systemd: munged,
# slurmctld and slurmd started by hand with a generated slurm.conf in directory $1, on private
# ports and a private munge socket so it never meets another cluster on the machine.
#   slurm_start DIR   returns 1 with $slurm_error set when it cannot start; exports SLURM_CONF
#   slurm_stop DIR    cancels every job and stops the daemons by their pid files
# Needs root (slurmd starts the jobs) and the slurmctld slurmd slurm-client munge packages.

slurm_start() {
  local t="$1"
  slurm_error=""
  for c in munged slurmctld slurmd sbatch scontrol scancel sinfo; do
    command -v "$c" >/dev/null || { slurm_error="$c is not installed (scripts/deps test installs slurmctld slurmd slurm-client munge)"; return 1; }
  done
  [[ $(id -u) -eq 0 ]] || { slurm_error="slurmd must run as root to start jobs"; return 1; }
  { id slurm && id munge; } >/dev/null 2>&1 || { slurm_error="the slurm and munge users are missing (reinstall the packages)"; return 1; }
  chmod 755 "$t"
  mkdir -p "$t/state" "$t/spool" "$t/munge"
  chown slurm "$t/state"
  chown munge "$t/munge"
  chmod 755 "$t/munge"
  local port=$((20000 + $$ % 20000)) sock="$t/munge/munge.sock"
  su -s /bin/sh munge -c "/usr/sbin/munged --socket=$sock --pid-file=$t/munge/munged.pid --log-file=$t/munge/munged.log --seed-file=$t/munge/seed" ||
    { slurm_error="munged does not start"; return 1; }
  local memory=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) / 2 ))
  cat >"$t/slurm.conf" <<CONF
ClusterName=vdbake$$
SlurmctldHost=localhost
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=slurm
SlurmdUser=root
StateSaveLocation=$t/state
SlurmdSpoolDir=$t/spool
SlurmctldPidFile=$t/state/slurmctld.pid
SlurmdPidFile=$t/slurmd.pid
SlurmctldLogFile=$t/state/slurmctld.log
SlurmdLogFile=$t/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$memory State=UNKNOWN
PartitionName=main Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF="$t/slurm.conf"
  /usr/sbin/slurmctld -f "$SLURM_CONF" || { slurm_error="slurmctld does not start: $(tail -n 2 "$t/state/slurmctld.log" 2>/dev/null)"; return 1; }
  /usr/sbin/slurmd -f "$SLURM_CONF" -N localhost || { slurm_error="slurmd does not start: $(tail -n 2 "$t/slurmd.log" 2>/dev/null)"; return 1; }
  for _ in $(seq 1 60); do
    [[ "$(sinfo -h -o %T 2>/dev/null)" == "idle" ]] && return 0
    sleep 0.5
  done
  slurm_error="the node never became idle: $(sinfo 2>&1 | tail -n 1)"
  return 1
}

slurm_stop() {
  local t="$1"
  [[ -f "$t/slurm.conf" ]] && SLURM_CONF="$t/slurm.conf" scancel --user=root >/dev/null 2>&1
  local pid
  for pid in "$t/slurmd.pid" "$t/state/slurmctld.pid" "$t/munge/munged.pid"; do
    [[ -f "$pid" ]] && kill "$(cat "$pid")" 2>/dev/null
  done
  sleep 1
  return 0
}

# Waits until none of the jobs listed in file $1 is pending or running (at most $2 s, default 300).
slurm_wait_jobs() {
  local limit=$(( ${2:-300} * 2 ))
  for _ in $(seq 1 "$limit"); do
    local busy=0 id
    while read -r id; do
      [[ -z "$id" ]] && continue
      scontrol show job "$id" 2>/dev/null | grep -Eq "JobState=(PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED|RESIZING|SUSPENDED)" && busy=1
    done <"$1"
    [[ $busy -eq 0 ]] && return 0
    sleep 0.5
  done
  return 1
}
