#!/usr/bin/env bash
# Configures and builds one CMake preset (default: release) after installing what is missing.
# Usage: scripts/build.sh [release|debug|asan|fuzz]
# With CI=true in the environment, compiler warnings on project code are errors.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
preset="${1:-release}"
cd "${root}"

bash scripts/setup.sh

export CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}"
extra=()
if [[ "${CI:-}" == "true" ]]; then
  # CI: warnings are errors, and every test's tool must be there (none may be skipped).
  extra+=(-DOMNI_WARNINGS_AS_ERRORS=ON -DOMNI_REQUIRE_TEST_TOOLS=ON)
fi
cmake --preset "${preset}" "${extra[@]}" >/dev/null
cmake --build --preset "${preset}"
