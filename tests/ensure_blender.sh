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
