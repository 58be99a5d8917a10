#!/usr/bin/env bash
# vdbake farm on a real Slurm: starts munged, slurmctld and slurmd on localhost with a generated
# slurm.conf in a temporary directory (private ports and munge socket, no systemd), submits a
# 2-frame x 4-part flame with `vdbake farm --submit`, waits for the jobs through
# `scontrol show job`, and compares the merged frames with a single bake, voxel for voxel and
# tile for tile. Then a second job set has one part cancelled while the set runs, is
# re-submitted, and only that part (and its frame's merge) runs again. The daemons are stopped
# by their pid files. Where Slurm is not installed or cannot be started it skips (exit 77) on a
# developer's machine and fails under CI (tests/service_skip.sh).
set -euo pipefail
vdbake="$(realpath "$1")"
recipes="$(realpath "$2")"
# shellcheck source=tests/service_skip.sh
. "$(dirname "$0")/service_skip.sh"

t="$(mktemp -d /tmp/vdbake-slurm.XXXXXX)"
# shellcheck source=tests/slurm_local.sh
. "$(dirname "$0")/slurm_local.sh"
trap 'slurm_stop "$t"; rm -rf "$t"' EXIT
slurm_start "$t" || skip_or_fail slurm_farm "$slurm_error"
mkdir -p "$t/out"

wait_jobs() { slurm_wait_jobs "$1" 300 || { echo "FAIL: jobs still running after 300 s"; squeue; return 1; }; }
echo "slurm up ($SLURM_CONF)"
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
