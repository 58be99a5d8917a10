# Sourced by the USD tests: Pixar's usd-core (the `pxr` module: Usd, UsdVol) in a venv under
# ${XDG_CACHE_HOME:-$HOME/.cache}/vdbake/usd, installed from the Python package registry on
# first use and reused after (CI on the same machine too). Sets $usd_python. Under CI=true a
# failed install fails the test; elsewhere it skips it (exit 77), saying why.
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
  if [[ "${CI:-}" == "true" ]]; then
    echo "$name: FAIL: cannot install usd-core (needs python3-venv and the Python package registry)" >&2
    exit 1
  fi
  echo "$name: skipped: cannot install usd-core into $venv" >&2
  exit 77
}
