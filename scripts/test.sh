#!/usr/bin/env bash
# Quick start, command 2: installs what is missing, builds a preset (default: release) and runs its
# whole ctest suite. .ci/run calls this verbatim.
# Usage: scripts/test.sh [release|debug|asan]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
bash "${root}/scripts/build.sh" "${preset}"
cd "${root}"
ctest --preset "${preset}" --parallel "$(nproc)"
