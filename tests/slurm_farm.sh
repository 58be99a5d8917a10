#!/usr/bin/env bash
# vdbake farm on a real Slurm: starts munged, slurmctld and slurmd on localhost with a generated
# slurm.conf in a temporary directory (private ports and munge socket, no systemd), submits a
# 2-frame x 4-part flame with `vdbake farm --submit`, waits for the jobs through
# `scontrol show job`, and compares the merged frames with a single bake, voxel for voxel and
# tile for tile. Then a second job set has one part cancelled while the set runs, is
# re-submitted, and only that part (and its frame's merge) runs again. The daemons are stopped
# by their pid files. Skips (exit 77) only where Slurm is not installed or cannot be started.
set -euo pipefail
vdbake="$(realpath "$1")"
recipes="$(realpath "$2")"
skip() { echo "SKIP: $*"; exit 77; }
for c in munged slurmctld slurmd sbatch scontrol scancel sinfo; do
  command -v "$c" >/dev/null || skip "$c is not installed (scripts/deps test installs slurmctld slurmd slurm-client munge)"
done
[[ $(id -u) -eq 0 ]] || skip "slurmd must run as root to start jobs; run this test as root"
id slurm >/dev/null 2>&1 && id munge >/dev/null 2>&1 || skip "the slurm and munge users are missing (reinstall the packages)"

t="$(mktemp -d /tmp/vdbake-slurm.XXXXXX)"
chmod 755 "$t"
mkdir -p "$t/state" "$t/spool" "$t/munge" "$t/out"
chown slurm "$t/state"
chown munge "$t/munge"
chmod 700 "$t/munge"
stop() {
  set +e
  [[ -f "$t/conf" ]] && SLURM_CONF="$t/slurm.conf" scancel --user=root >/dev/null 2>&1
  for pid in "$t/slurmd.pid" "$t/state/slurmctld.pid" "$t/munge/munged.pid"; do
    [[ -f "$pid" ]] && kill "$(cat "$pid")" 2>/dev/null
  done
  sleep 1
  rm -rf "$t"
}
trap stop EXIT

# Private ports and socket, so this cluster never meets another on the machine.
port=$((20000 + $$ % 20000))
sock="$t/munge/munge.sock"
su -s /bin/sh munge -c "/usr/sbin/munged --socket=$sock --pid-file=$t/munge/munged.pid --log-file=$t/munge/munged.log --seed-file=$t/munge/seed" ||
  skip "munged does not start ($(tail -n 1 "$t/munge/munged.log" 2>/dev/null))"
memory=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) / 2 ))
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
touch "$t/conf"
export SLURM_CONF="$t/slurm.conf"
/usr/sbin/slurmctld -f "$SLURM_CONF" || skip "slurmctld does not start: $(tail -n 3 "$t/state/slurmctld.log" 2>/dev/null)"
/usr/sbin/slurmd -f "$SLURM_CONF" -N localhost || skip "slurmd does not start: $(tail -n 3 "$t/slurmd.log" 2>/dev/null)"
for _ in $(seq 1 60); do
  [[ "$(sinfo -h -o %T 2>/dev/null)" == "idle" ]] && break
  sleep 0.5
done
[[ "$(sinfo -h -o %T 2>/dev/null)" == "idle" ]] || skip "the node never became idle: $(sinfo 2>&1 | tail -n 1)"
echo "slurm up on port $port"

# Waits until none of the jobs in file $1 is pending, running or requeued (300 s at most).
wait_jobs() {
  for _ in $(seq 1 600); do
    local busy=0
    while read -r id; do
      [[ -z "$id" ]] && continue
      scontrol show job "$id" 2>/dev/null | grep -Eq "JobState=(PENDING|RUNNING|CONFIGURING|COMPLETING|REQUEUED|RESIZING|SUSPENDED)" && busy=1
    done <"$1"
    [[ $busy -eq 0 ]] && return 0
    sleep 0.5
  done
  echo "FAIL: jobs still running after 300 s"; squeue; return 1
}
failed=0
flame="$recipes/flame.toml"
small=(--set domain.voxel_size=0.03)

# Case 1: 2 frames x 4 parts through Slurm == the single bake.
"$vdbake" farm "$flame" --slurm --parts 4 --frames 1-2 "${small[@]}" --cpus-per-task 1 -o "$t/out" --submit | tee "$t/submit1.log"
grep -q "submitted 8 part tasks and 2 merges" "$t/submit1.log" || { echo "FAIL: the first submission"; failed=1; }
wait_jobs "$t/out/farm/jobs"
"$vdbake" bake "$flame" --frames 1-2 "${small[@]}" -o "$t/single" >/dev/null
for f in 0001 0002; do
  if ! "$vdbake" compare "$t/single/flame_$f.vdb" "$t/out/flame_$f.vdb"; then
    echo "FAIL: frame $f through Slurm differs from the single bake"; cat "$t"/out/farm/logs/*.log; failed=1
  fi
done
"$vdbake" farm status "$t/out" | tee "$t/status1.log"
grep -q "2 of 2 frames merged" "$t/status1.log" || { echo "FAIL: status after case 1"; failed=1; }

# Case 2: one part cancelled while the set runs (one task at a time), re-submitted: only it runs again.
"$vdbake" farm "$flame" --slurm --parts 4 --frames 1-2 "${small[@]}" --cpus-per-task 1 --max-parallel 1 -o "$t/out2" --submit >"$t/submit2.log"
array=$(head -n 1 "$t/out2/farm/jobs")
scancel "${array}_6"  # frame 2, part 3: still pending behind the throttle
wait_jobs "$t/out2/farm/jobs"
[[ -e "$t/out2/flame.part03of04_0002.vdb" ]] && { echo "FAIL: the cancelled part ran"; failed=1; }
[[ -e "$t/out2/flame_0002.vdb" ]] && { echo "FAIL: frame 2 merged without its part 3"; failed=1; }
"$vdbake" farm status "$t/out2" | tee "$t/status2.log"
grep -q "part 3 of frame 2: missing" "$t/status2.log" || { echo "FAIL: status does not show the cancelled part missing"; failed=1; }
before=$(stat -c '%n %Y.%y' "$t"/out2/flame.part*.vdb "$t/out2/flame_0001.vdb" | sort)
sleep 1
"$vdbake" farm "$flame" --slurm --parts 4 --frames 1-2 "${small[@]}" --cpus-per-task 1 -o "$t/out2" --submit | tee "$t/resubmit.log"
grep -q "submitted 1 part tasks and 1 merges" "$t/resubmit.log" || { echo "FAIL: the re-submission did not pick exactly the missing part"; failed=1; }
wait_jobs "$t/out2/farm/jobs"
after=$(stat -c '%n %Y.%y' $(echo "$before" | cut -d' ' -f1) | sort)
[[ "$before" == "$after" ]] || { echo "FAIL: parts that were done were written again"; diff <(echo "$before") <(echo "$after"); failed=1; }
for f in 0001 0002; do
  "$vdbake" compare "$t/single/flame_$f.vdb" "$t/out2/flame_$f.vdb" || { echo "FAIL: re-submitted frame $f differs"; failed=1; }
done
[[ $failed -eq 0 ]] && echo "ok: Slurm farm bake equals the single bake; a cancelled part alone re-ran"
exit $failed
