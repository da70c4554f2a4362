#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds the release preset and runs the test
# bench. With no arguments it runs the section 4.2 kinematics check; any arguments go to omni-bench.
# Usage: scripts/bench.sh [omni-bench arguments]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "${root}/scripts/build.sh" release
if [[ $# -eq 0 ]]; then
  set -- check-kinematics
fi
exec "${root}/build/release/bin/omni-bench" "$@"
