#!/usr/bin/env bash
# The Slurm files `vdbake farm --slurm` writes, without a cluster: a stand-in `scontrol` on PATH
# says what MaxArraySize the "cluster" has (or fails, as where no Slurm runs), and the test reads
# the submit script and batch scripts farm wrote.
#   - the array limit comes from the cluster: arrays of MaxArraySize - 1 parts, also in the hint;
#   - --max-parallel K holds for the whole set: each array %K, each after the one before;
#   - output paths with blanks or quotes are quoted in `#SBATCH --output` as sbatch parses them,
#     a path with % (an --output pattern) is refused with one line and nothing written.
#   tests/cli_farm_scripts.sh VDBAKE RECIPES_DIR
set -euo pipefail
source "$(dirname "$0")/cli_checks.sh" "$@"  # $vdbake, $recipes, scratch $t, fail, refuse

small=(--set domain.resolution=64)
mkdir -p "$t/bin"
# scontrol_says MAX: `scontrol show config` prints MaxArraySize = MAX; empty MAX: it fails.
scontrol_says() {
  if [[ -n "$1" ]]; then
    printf '#!/bin/sh\necho "ClusterName             = test"\necho "MaxArraySize            = %s"\n' "$1" >"$t/bin/scontrol"
  else
    printf '#!/bin/sh\necho "slurm_load_ctl_conf error: Unable to contact slurm controller" >&2\nexit 1\n' >"$t/bin/scontrol"
  fi
  chmod +x "$t/bin/scontrol"
}
farm() { PATH="$t/bin:$PATH" "$vdbake" farm "$recipes/marble.toml" --slurm "${small[@]}" "$@"; }

# --- the array limit from the cluster, and --max-parallel over every array ---
scontrol_says 5
farm --parts 12 --max-parallel 2 -o "$t/chunks" >"$t/chunks.out" || fail "farm --parts 12 --max-parallel 2"
submit="$t/chunks/farm/submit.sh"
arrays=$(grep -c 'sbatch --parsable --array=' "$submit" || true)
[[ "$arrays" == 3 ]] || fail "MaxArraySize 5: expected 3 arrays of at most 4 parts, got $arrays: $(grep array "$submit")"
grep -q '^a0=$(sbatch --parsable --array=0-3%2 --export' "$submit" || fail "first array: $(grep '^a0=' "$submit")"
grep -q '^a1=$(sbatch --parsable --array=0-3%2 --dependency=afterany:$a0 ' "$submit" ||
  fail "second array does not wait for the first: $(grep '^a1=' "$submit")"
grep -q '^a2=$(sbatch --parsable --array=0-3%2 --dependency=afterany:$a1 ' "$submit" ||
  fail "third array does not wait for the second: $(grep '^a2=' "$submit")"
grep -q -- '--array=0-3%2 part.sbatch tasks.txt)' "$t/chunks.out" || fail "hint ignores MaxArraySize: $(cat "$t/chunks.out")"
echo "ok   MaxArraySize 5: 3 arrays, each %2 after the one before; the hint says --array=0-3%2"

# Without --max-parallel the arrays run side by side, as before.
farm --parts 12 -o "$t/free" >/dev/null || fail "farm --parts 12"
grep -q 'dependency=afterany' "$t/free/farm/submit.sh" && fail "arrays chained without --max-parallel"
echo "ok   without --max-parallel the arrays do not wait for each other"

# No cluster to ask: Slurm's default MaxArraySize (1001), one array.
scontrol_says ""
farm --parts 12 -o "$t/nocluster" >"$t/nocluster.out" || fail "farm without a cluster"
grep -q -- '--array=0-11 part.sbatch tasks.txt)' "$t/nocluster.out" || fail "hint without a cluster: $(cat "$t/nocluster.out")"
[[ $(grep -c 'sbatch --parsable --array=' "$t/nocluster/farm/submit.sh") == 1 ]] || fail "expected one array without a cluster"
echo "ok   no cluster: one array of 12 (MaxArraySize 1001, Slurm's default)"

# --- output paths: quoted as sbatch reads them, or refused ---
scontrol_says 1001
spaced="$t/out dir/with \"quotes\" #1"
farm --parts 2 -o "$spaced" >/dev/null || fail "farm -o with blanks, quotes and #"
want="#SBATCH --output=\"$t/out dir/with \\\"quotes\\\" #1/farm/logs/slurm-%A_%a.out\""
grep -qxF "$want" "$spaced/farm/part.sbatch" || fail "part.sbatch --output: $(grep output "$spaced/farm/part.sbatch"), expected $want"
grep -qxF "#SBATCH --output=\"$t/out dir/with \\\"quotes\\\" #1/farm/logs/slurm-%j.out\"" "$spaced/farm/merge.sbatch" ||
  fail "merge.sbatch --output: $(grep output "$spaced/farm/merge.sbatch")"
# sh reads the same path back from the part's command line (the task's -o).
grep -qF -- "'-o' '$spaced'" "$spaced/farm/part.sbatch" || fail "the part's -o is not the directory: $(tail -1 "$spaced/farm/part.sbatch")"
echo "ok   an output directory with blanks, quotes and # is double-quoted in #SBATCH --output"
plain="$t/plain"
farm --parts 2 -o "$plain" >/dev/null || fail "farm -o plain"
grep -qxF "#SBATCH --output=$plain/farm/logs/slurm-%A_%a.out" "$plain/farm/part.sbatch" || fail "a plain path is no longer as before"
refuse "an output directory with %" "sbatch reads % in --output as a pattern" farm --parts 2 -o "$t/100%done"
[[ ! -e "$t/100%done" ]] || fail "farm wrote into $t/100%done before refusing it"

exit $failed
