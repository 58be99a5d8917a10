# Sourced by the CLI tests that run many cases and report every failure before they exit
# (cli_parts_merge.sh, cli_farm_settings.sh), as `source cli_checks.sh "$@"`: takes VDBAKE
# RECIPES_DIR into $vdbake and $recipes, makes the scratch directory $t (removed on exit), and
# defines `fail` (records a failure in $failed and goes on) and `refuse`.
vdbake="$1"
recipes="$2"
t="$(mktemp -d)"
trap 'rm -rf "$t"' EXIT
failed=0
fail() { echo "FAIL $*"; failed=1; }

# refuse WHAT EXPECTED-TEXT COMMAND...: bad input's contract, exit 2 and one line on stderr
# holding EXPECTED-TEXT.
refuse() {
  local what="$1" text="$2"; shift 2
  local err status=0
  err="$("$@" 2>&1 >/dev/null)" || status=$?
  if [[ $status -ne 2 ]]; then fail "$what: exit $status, expected 2 ($err)"; return; fi
  if [[ "$(printf '%s\n' "$err" | wc -l)" -ne 1 || "$err" != *"$text"* ]]; then fail "$what: message '$err'"; return; fi
  echo "ok   refuses $what: $err"
}
