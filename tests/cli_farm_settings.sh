#!/usr/bin/env bash
# `vdbake farm` resolves every setting once, when it writes the job set, and passes it to every
# task: a --target-error (flag or recipe) is probed once and each part gets the chosen sampling
# beside the target (`bake --sampling S --target-error E`: it reads the farm's probe results from
# OUTDIR and never probes), so all parts of a frame bake the same quality and carry the single
# bake's accuracy metadata and key; --max-memory and --compression reach every task. Checked on
# the plan JSON, then by running the planned commands (no Slurm needed) and comparing the merged
# frame with a single --target-error bake, voxels and metadata key by key.
#   tests/cli_farm_settings.sh VDBAKE RECIPES_DIR
set -euo pipefail
source "$(dirname "$0")/cli_checks.sh" "$@"  # $vdbake, $recipes, scratch $t, fail, refuse
source "$(dirname "$0")/service_skip.sh"      # skip_check, finish

small=(--set domain.resolution=32)
target=1e-2

# commands PLAN.json: the plan's sampling and target, then each task's kind and command, one task
# a line (tab separated, $SLURM_CPUS_PER_TASK as 1), in plan order.
commands() {
  python3 -c '
import json, sys
plan = json.load(open(sys.argv[1]))
print(plan["sampling"] if plan["sampling"] is not None else "-", plan["target_error"] or "-")
for t in plan["tasks"]:
    print("\t".join([t["kind"]] + [a.replace("$SLURM_CPUS_PER_TASK", "1") for a in t["command"]]))
' "$1"
}

# --- a target error given to farm: resolved once, passed as --sampling ---
out="$t/farm"
# fpN on the merges: they spend the budget the merged frame's accuracy metadata leaves, so the
# .nvdb is the single bake's byte for byte.
nvdb=(--nanovdb --nanovdb-codec fpN)
"$vdbake" farm "$recipes/marble.toml" --plan json --parts 4 -o "$out" "${small[@]}" --target-error "$target" \
  --max-memory 3G "${nvdb[@]}" >"$t/plan.json" 2>"$t/farm.err" || { fail "farm --plan json --target-error"; cat "$t/farm.err"; }
grep -q "chose" "$t/farm.err" || fail "farm did not report the target's choice: $(cat "$t/farm.err")"
commands "$t/plan.json" >"$t/commands"
read -r sampling recorded <"$t/commands"
[[ "$sampling" == ss* || "$sampling" == adaptive* ]] || fail "the plan records no resolved sampling ($sampling)"
[[ "$recorded" == "density=0.01" ]] || fail "the plan records target $recorded, expected density=0.01"
parts=0
while IFS=$'\t' read -r -a argv; do
  kind="${argv[0]}"
  argv=("${argv[@]:1}")
  line="${argv[*]}"
  [[ "$kind" == part ]] || continue
  parts=$((parts + 1))
  [[ "$line" == *"--sampling $sampling"* && "$line" == *"--target-error density=0.01"* ]] \
    || fail "part task without --sampling $sampling and --target-error density=0.01: $line"
  [[ "$line" == *"--max-memory 3G"* ]] || fail "part task without --max-memory 3G: $line"
done < <(tail -n +2 "$t/commands")
[[ $parts -eq 4 ]] || fail "the plan has $parts part tasks, expected 4"
grep -q "^sampling=$sampling$" "$out/farm/spec" || fail "the job set's spec lacks sampling=$sampling"
grep -q -- "--sampling' '$sampling'" "$out/farm/part.sbatch" || fail "part.sbatch does not pass --sampling $sampling"

# Run the planned tasks as a farm would: no part probes (it prints no choice and leaves the farm's
# sidecar as it was), and the merged frame equals a single bake that resolves the target itself.
sidecar_sum="$(md5sum "$out/marble.probe")" || fail "farm wrote no probe sidecar into OUTDIR"
while IFS=$'\t' read -r -a argv; do
  kind="${argv[0]}"
  argv=("${argv[@]:1}")
  "${argv[@]}" >"$t/task.log" 2>&1 || { fail "$kind task failed: ${argv[*]}"; cat "$t/task.log"; }
  grep -qi "chose\|took" "$t/task.log" && fail "a $kind task probed: $(cat "$t/task.log")"
done < <(tail -n +2 "$t/commands")
[[ "$(md5sum "$out/marble.probe")" == "$sidecar_sum" ]] || fail "a part task rewrote the probe sidecar (it probed)"
"$vdbake" bake "$recipes/marble.toml" -o "$t/single" "${small[@]}" --target-error "$target" "${nvdb[@]}" \
  >"$t/single.log" 2>&1 || { fail "single bake --target-error"; cat "$t/single.log"; }
grep -q "density *fpN .*(tolerance" "$t/single.log" || fail "the single bake stored no fpN density: $(grep density "$t/single.log")"
cmp -s "$t/single/marble.nvdb" "$out/marble.nvdb" || fail "the farm's fpN .nvdb differs from the single bake's"
grep -q "chose $sampling " "$t/single.log" || fail "the single bake chose otherwise than the farm ($sampling): $(grep chose "$t/single.log")"
"$vdbake" compare "$t/single/marble.vdb" "$out/marble.vdb" >/dev/null \
  || fail "the farm's merged frame differs from the single --target-error bake"
# The merged frame's metadata, key by key, is the single bake's (the merge adds the partition;
# the recipe path is the farm's snapshot of the recipe, same text and hash).
metadata() {
  "$vdbake" info "$1" | sed -n '/^metadata:/,/^recipe:/p' | grep '^  ' |
    grep -v '^  vdbake:part_count = \|^  vdbake:partition = \|^  vdbake:recipe_path = '
}
metadata "$t/single/marble.vdb" >"$t/single.meta"
metadata "$out/marble.vdb" >"$t/merged.meta"
for key in vdbake:bake_key vdbake:target_error vdbake:target_choice vdbake:target_probe vdbake:expected_error; do
  grep -q "^  $key = " "$t/single.meta" || fail "the single bake has no $key"
done
diff -u "$t/single.meta" "$t/merged.meta" >"$t/meta.diff" || { fail "the merged frame's metadata differs from the single bake's"; cat "$t/meta.diff"; }
"$vdbake" bake "$recipes/marble.toml" -o "$out" "${small[@]}" --target-error "$target" >"$t/again.log" 2>&1 \
  || { fail "bake --target-error over the farm's output"; cat "$t/again.log"; }
grep -q "up to date" "$t/again.log" || fail "bake after the farm does not find the merged frame up to date: $(cat "$t/again.log")"
# A part without its farm's probe results refuses (exit 2) rather than probe or guess.
refuse "a part without the farm's sidecar" "does not hold the farm's probe results" \
  "$vdbake" bake "$recipes/marble.toml" -o "$t/nosidecar" "${small[@]}" --parts 4 --part 1 --sampling "$sampling" --target-error "$target"
"$vdbake" farm status "$out" >"$t/status" 2>&1 || fail "farm status"
grep -q "1 of 1 frames merged" "$t/status" || fail "farm status does not find the frame merged: $(cat "$t/status")"
echo "ok   farm --target-error $target: resolved once to $sampling, passed to 4 parts with --max-memory, merged = single bake (voxels, metadata, fpN .nvdb, up to date)"

# --- the recipe's own [quality] target_error: resolved by farm too; parts do not probe it ---
{ cat "$recipes/marble.toml"; printf '\n[quality]\ntarget_error = %s\n' "$target"; } >"$t/marble_te.toml"
"$vdbake" farm "$t/marble_te.toml" --plan json --parts 2 -o "$t/recipe_te" "${small[@]}" >"$t/plan2.json" 2>"$t/farm2.err" \
  || { fail "farm of a recipe with target_error"; cat "$t/farm2.err"; }
commands "$t/plan2.json" >"$t/commands2"
read -r sampling2 _ <"$t/commands2"
[[ "$sampling2" == "$sampling" ]] || fail "the recipe's target_error resolved to $sampling2, the flag's to $sampling"
IFS=$'\t' read -r -a argv < <(sed -n 2p "$t/commands2")
argv=("${argv[@]:1}")
"${argv[@]}" >"$t/task2.log" 2>&1 || { fail "part of the recipe-target farm"; cat "$t/task2.log"; }
grep -qi "chose\|took" "$t/task2.log" && fail "a part probed the recipe's target_error: $(cat "$t/task2.log")"
echo "ok   a recipe's target_error: resolved by farm to $sampling2, its parts do not probe"

# --- --compression: farm passes it to every part and to the merge, which writes the frame with it ---
"$vdbake" farm "$recipes/marble.toml" --plan json --parts 2 -o "$t/comp" "${small[@]}" --compression none \
  >"$t/plan3.json" 2>"$t/farm3.err" || { fail "farm --compression none"; cat "$t/farm3.err"; }
commands "$t/plan3.json" >"$t/commands3"
tasks=0
while IFS=$'\t' read -r -a argv; do
  kind="${argv[0]}"
  argv=("${argv[@]:1}")
  [[ "${argv[*]}" == *"--compression none"* ]] || fail "a $kind task without --compression none: ${argv[*]}"
  "${argv[@]}" >"$t/task3.log" 2>&1 || { fail "$kind task failed: ${argv[*]}"; cat "$t/task3.log"; }
  tasks=$((tasks + 1))
done < <(tail -n +2 "$t/commands3")
[[ $tasks -eq 3 ]] || fail "the plan has $tasks tasks, expected 2 parts and a merge"
grep -q "^compression=none$" "$t/comp/farm/spec" || fail "the job set's spec lacks compression=none"
if command -v vdb_print >/dev/null 2>&1; then
  vdb_print -l -m "$t/comp/marble.vdb" >"$t/print3" 2>&1 || fail "vdb_print of the merged frame"
  grep -q "file_compression: active values" "$t/print3" || fail "the merged frame is not written without Blosc: $(grep compression "$t/print3")"
  grep -q "blosc" "$t/print3" && fail "the merged frame has a Blosc grid: $(grep compression "$t/print3")"
  echo "ok   farm --compression none: on every task, the merged frame written without Blosc"
else
  echo "ok   farm --compression none: on every task"
  skip_check cli_farm_settings "the merged frame's compression: vdb_print is not installed (scripts/deps test installs libopenvdb-tools)"
fi

# --- --max-memory reaches the task: a limit below the part's estimate refuses it there ---
"$vdbake" farm "$recipes/marble.toml" --plan json --parts 2 -o "$t/tight" "${small[@]}" --max-memory 1K >"$t/plan3.json" \
  || fail "farm --max-memory 1K"
commands "$t/plan3.json" >"$t/commands3"
IFS=$'\t' read -r -a argv < <(sed -n 2p "$t/commands3")
argv=("${argv[@]:1}")
status=0
"${argv[@]}" >"$t/task3.log" 2>&1 || status=$?
if [[ $status -ne 2 ]] || ! grep -q "memory limit is 1.0 KiB" "$t/task3.log"; then
  fail "a part under farm --max-memory 1K: exit $status, $(cat "$t/task3.log")"
else
  echo "ok   farm --max-memory 1K reaches the part task: $(tail -n 1 "$t/task3.log" | cut -c1-80)..."
fi

# --- without a target nothing changes: no --sampling, no target recorded ---
"$vdbake" farm "$recipes/marble.toml" --plan json --parts 2 -o "$t/plain" "${small[@]}" --quality final >"$t/plan4.json"
commands "$t/plan4.json" >"$t/commands4"
read -r none recorded4 <"$t/commands4"
[[ "$none" == "-" && "$recorded4" == "-" ]] || fail "a farm without a target records sampling $none, target $recorded4"
grep -q -- "--sampling" "$t/commands4" && fail "a farm without a target passes --sampling"
grep -q -- "--quality	final" "$t/commands4" || fail "farm --quality final does not reach the tasks"
echo "ok   farm without a target: --quality final passed, no --sampling"

# --- refusals: one line, exit 2 ---
m="$recipes/marble.toml"
refuse "farm --max-memory junk" "expected a size" "$vdbake" farm "$m" --plan json --parts 2 -o "$t/x" --max-memory lots
refuse "farm --target-error with --quality" "both choose the sampling" \
  "$vdbake" farm "$m" --plan json --parts 2 -o "$t/x" --target-error "$target" --quality final
refuse "bake --sampling of no candidate" "expected one of" "$vdbake" bake "$m" -o "$t/x" --sampling ss6
refuse "bake --sampling with --quality" "both choose the sampling" "$vdbake" bake "$m" -o "$t/x" --sampling ss2 --quality final
# CLI11's own refusal: its line and its "Run with --help" hint.
status=0
err="$("$vdbake" bake "$m" -o "$t/x" --compression zip 2>&1 >/dev/null)" || status=$?
[[ $status -eq 2 && "$err" == *"--compression: zip not in {auto,blosc,none}"* ]] \
  || fail "bake --compression zip: exit $status, '$err'"
[[ -e "$t/x" ]] && fail "a refused command wrote $t/x"
finish cli_farm_settings $failed
