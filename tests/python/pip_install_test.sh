#!/usr/bin/env bash
# `pip install .` of the source tree into a fresh virtual environment (pyproject.toml,
# scikit-build-core; its build requirements from the package index), then, from outside the source
# tree and without PYTHONPATH, the installed package: its module and data are the wheel's, and it
# runs every shipped scenario to the build tree's omni-bench metrics.json, byte for byte.
# Usage: pip_install_test.sh SOURCE_DIR OMNI_BENCH WORK_DIR
set -euo pipefail
src=$1
bench=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
unset PYTHONPATH OMNI_DATA_DIR
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
echo "pip install $src (its build in $work/build)"
CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}" "$work/venv/bin/pip" install --quiet \
  --disable-pip-version-check --config-settings=build-dir="$work/build" "$src"
cd "$work"
OMNI_BENCH="$bench" OMNI_SOURCE_DIR="$src" VENV="$work/venv" "$work/venv/bin/python" - <<'PY'
import glob
import os
import subprocess

import omnibench

venv = os.environ["VENV"]
assert omnibench.__file__.startswith(venv), omnibench.__file__
data = os.path.join(os.path.dirname(omnibench.__file__), "data")
assert os.environ["OMNI_DATA_DIR"] == data, os.environ["OMNI_DATA_DIR"]
names = sorted(os.path.basename(p)[:-5] for p in glob.glob(os.path.join(os.environ["OMNI_SOURCE_DIR"], "scenarios", "*.yaml")))
assert len(names) >= 12, names
shipped = sorted(os.path.basename(p)[:-5] for p in glob.glob(os.path.join(data, "scenarios", "*.yaml")))
assert shipped == names, (shipped, names)
for name in names:
    cli = subprocess.run([os.environ["OMNI_BENCH"], "run", name, "--json"], capture_output=True, text=True).stdout
    ours = omnibench.run(name)
    assert ours.to_json() == cli, name
    assert omnibench.Scenario.load(name).path.startswith(data)
print(f"the installed omnibench ran {len(names)} shipped scenarios to omni-bench's metrics.json, byte for byte")
PY
