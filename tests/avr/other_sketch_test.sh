#!/usr/bin/env bash
# A sketch built for another robot (robot.hpp with 1440 counts a turn) run with the paper robot's
# file: the bench reads the firmware the board runs from its RAM and refuses, naming both values,
# instead of reading the telemetry as the paper robot's. Usage: other_sketch_test.sh BIN_DIR SOURCE_DIR WORK_DIR
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../apps/check_lib.sh"
bin=$1
src=$2
work=$3
rm -rf "$work" && mkdir -p "$work/src/firmware/arduino"
cp -r "$src/firmware/arduino/omni_firmware" "$work/src/firmware/arduino/"
ln -s "$src/include" "$work/src/include"
sed -i 's/c.counts_per_rev = 550.0f;/c.counts_per_rev = 1440.0f;/' "$work/src/firmware/arduino/omni_firmware/robot.hpp"
check "the variant says 1440 counts" grep -q "1440.0f" "$work/src/firmware/arduino/omni_firmware/robot.hpp"
bash "$src/tests/firmware/arduino_build.sh" "$work/src" "$work/build" > "$work/build.log" 2>&1
check "the variant builds for the Mega 2560" test -f "$work/build/omni_firmware.elf"
"$bin/omni-bench" run fig9-forward --link avr --elf "$work/build/omni_firmware.elf" > "$work/run.out" 2>"$work/run.err"
status=$?
cat "$work/run.err"
check "the run is refused as bad input (exit 2)" test "$status" -eq 2
check "the refusal names the board's counts and the robot file's" grep -q "encoder counts per wheel turn 550 (the sketch's: 1440)" "$work/run.err"
"$bin/omni-bench" run fig9-forward --link avr > "$work/own.out" 2>"$work/own.err"
check "the build's own sketch runs the same robot file" test $? -eq 0
echo "$passed passed, $failed failed"
test "$failed" -eq 0
