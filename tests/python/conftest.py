"""What the Python tests share: the omni-bench program to compare with, and the shipped files.

ctest (tests/CMakeLists.txt, label python) gives OMNI_BENCH, the build's omni-bench, and
OMNI_SOURCE_DIR, the source tree, and puts the build's python/ first on PYTHONPATH.
"""

import os
import pathlib
import subprocess

import pytest


def _env(name: str) -> str:
    value = os.environ.get(name)
    if not value:
        raise RuntimeError(f"{name} is not set: run these tests through ctest (ctest -L python)")
    return value


@pytest.fixture(scope="session")
def omni_bench() -> str:
    return _env("OMNI_BENCH")


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    return pathlib.Path(_env("OMNI_SOURCE_DIR"))


def run_cli(omni_bench: str, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    done = subprocess.run([omni_bench, *args], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"omni-bench {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done
