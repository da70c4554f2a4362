#!/usr/bin/env bash
# Installs the Debian packages in scripts/debian-packages.txt that are missing.
# Idempotent and quiet when there is nothing to do. Needs root (or sudo) only when it installs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
list="${here}/debian-packages.txt"

mapfile -t wanted < <(sed -e 's/#.*//' -e 's/[[:space:]]//g' "${list}" | grep -v '^$')

missing=()
for pkg in "${wanted[@]}"; do
  status="$(dpkg-query -W -f='${db:Status-Status}' "${pkg}" 2>/dev/null || true)"
  [[ "${status}" == "installed" ]] || missing+=("${pkg}")
done

# The Python tests' own packages (python/requirements-test.txt, from the package index) in a virtual
# environment over Debian's python3, build/python-venv: made or brought up to date when the list
# is newer than what it holds. ctest runs the Python tests with its interpreter (docs/python.md).
python_venv() {
  local venv="${here}/../build/python-venv"
  local wanted_list="${here}/../python/requirements-test.txt"
  [[ -x /usr/bin/python3 && -f "${wanted_list}" ]] || return 0
  if [[ -f "${venv}/.requirements" ]] && cmp -s "${wanted_list}" "${venv}/.requirements"; then
    return 0
  fi
  echo "setup.sh: the Python tests' packages into build/python-venv"
  /usr/bin/python3 -m venv --system-site-packages "${venv}"
  "${venv}/bin/python" -m pip install --quiet --disable-pip-version-check -r "${wanted_list}"
  cp "${wanted_list}" "${venv}/.requirements"
}

if [[ ${#missing[@]} -eq 0 ]]; then
  python_venv
  exit 0
fi

if ! command -v apt-get >/dev/null 2>&1; then
  echo "setup.sh: apt-get not found; install by hand: ${missing[*]}" >&2
  exit 1
fi

sudo_cmd=()
if [[ "$(id -u)" -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "setup.sh: these packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "setup.sh: installing ${#missing[@]} package(s): ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup.sh: done"
python_venv
