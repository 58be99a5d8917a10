# Sourced by the USD tests: Pixar's usd-core (the `pxr` module: Usd, UsdVol) in a venv under
# ${XDG_CACHE_HOME:-$HOME/.cache}/vdbake/usd, installed from the Python package registry on
# first use and reused after (CI on the same machine too). Sets $usd_python. A failed install
# is tests/service_skip.sh's skip_or_fail: a skip (exit 77) on a developer's machine, a
# failure under CI.
source "$(dirname "${BASH_SOURCE[0]}")/service_skip.sh"
ensure_usd() {
  local name=$1
  local venv="${XDG_CACHE_HOME:-$HOME/.cache}/vdbake/usd"
  usd_python="$venv/bin/python"
  if "$usd_python" -c 'from pxr import Usd, UsdVol' 2>/dev/null; then return 0; fi
  echo "$name: installing usd-core into $venv" >&2
  mkdir -p "$(dirname "$venv")"
  if python3 -m venv "$venv" >&2 && "$venv/bin/pip" install -q usd-core >&2 &&
     "$usd_python" -c 'from pxr import Usd, UsdVol'; then
    return 0
  fi
  skip_or_fail "$name" "cannot install usd-core into $venv (needs python3-venv and the Python package registry)"
}
