#!/usr/bin/env bash
# Stands in for a test whose tool is missing on this machine: says which and how to get it, and
# exits 77, which ctest reports as skipped (SKIP_RETURN_CODE), never as passed.
echo "skipped: $1 is not installed here (bash scripts/setup.sh installs it; CI always has it)"
exit 77
