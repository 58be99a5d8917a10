# Sourced by the Blender tests: installs Blender on demand (it is big and only these tests
# need it, so it is not a build dependency). $1: the test's name, for messages.
ensure_blender() {
  local name=$1
  command -v blender >/dev/null 2>&1 && return 0
  if [[ $(id -u) -ne 0 ]]; then
    echo "$name: blender is not installed and installing it needs root" >&2
    return 1
  fi
  echo "$name: installing blender with apt-get"
  export DEBIAN_FRONTEND=noninteractive
  # Wait for the dpkg lock rather than fail: other jobs on the machine may be installing.
  apt-get -o DPkg::Lock::Timeout=600 update
  apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends blender
  command -v blender >/dev/null || { echo "$name: blender still not on PATH" >&2; return 1; }
}

# The render tests' common start (blender_marble, blender_flame, blender_parts), called as
# `blender_test_start NAME "$@"`: takes VDBAKE_BINARY SOURCE_DIR into $vdbake and $src, makes
# sure Blender is there, and makes $work, removed when the test passes and kept (and named on
# stderr) when it fails: its bakes and pictures are the first thing to look at.
blender_test_start() {
  blender_test_name=$1
  shift
  if [[ $# -ne 2 ]]; then
    echo "usage: $0 VDBAKE_BINARY SOURCE_DIR" >&2
    exit 2
  fi
  vdbake=$1
  src=$2
  ensure_blender "$blender_test_name" || exit 1
  work=$(mktemp -d)
  trap 'rc=$?; if [[ $rc -eq 0 ]]; then rm -rf "$work"; else echo "$blender_test_name: files kept in $work" >&2; fi' EXIT
}
