#!/usr/bin/env bash
# scripts/lcm-spy.sh starts lcm-spy on Java 17 with omnibench's types (Debian's own lcm-spy script
# does not start: -Xincgc). Under Xvfb, in a private network namespace; it must still be running
# after 8 s and have found the eleven types. Usage: lcm_spy_test.sh SOURCE_DIR
set -uo pipefail
src=$1
source "$(dirname "${BASH_SOURCE[0]}")/check_lib.sh"
setup_loopback_multicast
log=$(mktemp)
timeout 8 xvfb-run -a bash "$src/scripts/lcm-spy.sh" --lcm-url='udpm://239.255.76.67:7667?ttl=0' >"$log" 2>&1
status=$?
check "lcm-spy is still running after 8 s" test "$status" -eq 124
check "it found omnibench's eleven LCM types" grep -q "Found 11 LCM types" "$log"
cat "$log" | head -5
rm -f "$log"
echo "$passed passed, $failed failed"
test "$failed" -eq 0
