#!/usr/bin/env bash
# Quick start, command 1: installs what is missing, builds the release preset and runs the test
# bench. With no arguments it runs the paper suite on the built-in simulator (omni-bench paper);
# any arguments go to omni-bench instead.
# Usage: scripts/bench.sh [omni-bench arguments]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "${root}/scripts/build.sh" release
if [[ $# -eq 0 ]]; then
  set -- paper
fi
exec "${root}/build/release/bin/omni-bench" "$@"
