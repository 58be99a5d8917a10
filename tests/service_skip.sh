# Sourced by the tests that need a service a developer's machine may not offer (a local Slurm
# cluster, a tmpfs mount, an X server): `skip_or_fail NAME WHY` ends the test when it is missing.
#
# On a developer's machine (no root, no Xvfb) that is a skip: exit 77, which ctest reports as
# skipped (the test's SKIP_RETURN_CODE), never as passed. Under CI (CI set to anything but empty,
# `false` or `0`; CI services set CI=true, and .ci/run sets it when they do not) the machine has
# every service, because `scripts/test` installs them (scripts/deps test) and CI runs as root: a
# service that does not start there is a failure, exit 1, or CI would stay green without the test.

# True when this run is CI's.
under_ci() {
  [[ -n "${CI:-}" && "${CI}" != "false" && "${CI}" != "0" ]]
}

# skip_or_fail NAME WHY...: exit 77 (skipped) on a developer's machine, exit 1 under CI.
skip_or_fail() {
  local name=$1
  shift
  if under_ci; then
    echo "$name: FAIL: $* (CI=$CI: under CI a test whose service does not start fails, it does not skip)"
    exit 1
  fi
  echo "$name: SKIP: $*"
  exit 77
}

# For a test that goes on when one of its checks cannot run here: `skip_check NAME WHY...` says
# so (never "ok"), and `finish NAME FAILED` ends the test: 1 if anything failed, else as
# skip_or_fail when a check was skipped (77 here, 1 under CI), else 0.
skipped_checks=0
skip_check() {
  local name=$1
  shift
  echo "$name: SKIP one check: $*"
  skipped_checks=1
}
finish() {
  [[ $2 -eq 0 ]] || exit 1
  [[ $skipped_checks -eq 0 ]] || skip_or_fail "$1" "a check above could not run here"
  exit 0
}
