#!/usr/bin/env bash
# `vdbake compare A B` answers as diff does, for this command alone: 0 the same grids tile for
# tile, 1 they differ (the difference on stdout), 2 trouble: a missing, unreadable, damaged or
# foreign file, or a bad command line, with one error line and nothing on stdout. A typo in a
# script must not read as "they differ".
#   tests/cli_compare.sh VDBAKE RECIPES_DIR
set -euo pipefail
source "$(dirname "$0")/cli_checks.sh" "$@"  # $vdbake, $recipes, scratch $t, fail, refuse

small=(--set domain.voxel_size=0.1 --no-previews)
"$vdbake" bake "$recipes/marble.toml" -o "$t/a" "${small[@]}" >/dev/null
"$vdbake" bake "$recipes/marble.toml" -o "$t/b" "${small[@]}" --threads 1 >/dev/null
"$vdbake" bake "$recipes/marble.toml" -o "$t/c" "${small[@]}" --set fields.turb.octaves=3 >/dev/null
a="$t/a/marble.vdb" b="$t/b/marble.vdb" c="$t/c/marble.vdb"

# answer WHAT EXPECTED-STATUS STDOUT-TEXT A B: compare's status and its line on stdout.
answer() {
  local what="$1" want="$2" text="$3" out status=0
  out="$("$vdbake" compare "$4" "$5" 2>"$t/err")" || status=$?
  if [[ $status -ne $want ]]; then fail "$what: exit $status, expected $want ($out $(cat "$t/err"))"; return; fi
  if [[ "$out" != *"$text"* || -s "$t/err" ]]; then fail "$what: stdout '$out', stderr '$(cat "$t/err")'"; return; fi
  echo "ok   $what: exit $status, $out"
}
answer "the same bake at two thread counts" 0 "hold identical grids" "$a" "$b"
answer "a file with itself" 0 "hold identical grids" "$a" "$a"
answer "another octave count" 1 "differ:" "$a" "$c"
answer "the other way round" 1 "differ:" "$c" "$a"

# trouble WHAT EXPECTED-TEXT ARGS...: exit 2, one error line, nothing on stdout.
trouble() {
  local what="$1" text="$2"; shift 2
  local out
  out="$("$vdbake" compare "$@" 2>/dev/null)" || true
  [[ -z "$out" ]] || { fail "$what: printed '$out' on stdout"; return; }
  refuse "$what" "$text" "$vdbake" compare "$@"
}
trouble "a missing first file" "$t/missing.vdb" "$t/missing.vdb" "$a"
trouble "a missing second file" "$t/missing.vdb" "$a" "$t/missing.vdb"
head -c 200 "$a" >"$t/truncated.vdb"
trouble "a truncated file" "damaged .vdb" "$a" "$t/truncated.vdb"
printf 'not a volume\n' >"$t/text.vdb"
trouble "a file that is not a .vdb" "text.vdb" "$t/text.vdb" "$a"
trouble "a directory" "$t/a: it is a directory, not a .vdb file" "$t/a" "$a"
mkfifo "$t/fifo.vdb"
trouble "a FIFO (its open would block)" "it is a FIFO" "$t/fifo.vdb" "$a"

# A bad command line: CLI11's refusal (its line and a --help hint), exit 2.
for args in "" "$a" "$a $b $c" "--frobnicate $a $b"; do
  status=0
  # shellcheck disable=SC2086
  "$vdbake" compare $args >/dev/null 2>&1 || status=$?
  [[ $status -eq 2 ]] && echo "ok   compare ${args:-with no arguments}: exit 2" || fail "compare $args: exit $status, expected 2"
done
exit $failed
