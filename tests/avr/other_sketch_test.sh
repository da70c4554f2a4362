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
# The way the docs give for a robot of one's own: its robot.hpp written from its robot file.
cat > "$work/mine.yaml" <<'YAML'
name: mine
geometry: {wheel_radius_m: 0.03, base_radius_m: 0.09}
encoder: {counts_per_rev: 1440}
YAML
shipped_before=$(cat "$src"/firmware/arduino/omni_firmware/* | sha256sum)
OMNI_BENCH="$bin/omni-bench" bash "$src/scripts/build-sketch.sh" "$work/mine.yaml" "$work/mine" > "$work/mine.out" 2>&1
check "scripts/build-sketch.sh builds the sketch for it" test -f "$work/mine/build/omni_firmware.elf"
check "and leaves the shipped sketch as it was" test "$(cat "$src"/firmware/arduino/omni_firmware/* | sha256sum)" = "$shipped_before"
"$bin/omni-bench" run fig9-forward --robot-config "$work/mine.yaml" --link avr \
  --elf "$work/mine/build/omni_firmware.elf" > "$work/mine_run.out" 2>"$work/mine_run.err"
check "that sketch runs that robot (its firmware read back from the board matches)" test $? -eq 0
"$bin/omni-bench" sketch-config > "$work/paper.hpp"
check "sketch-config of the shipped robot gives the shipped robot.hpp's numbers" python3 - \
  "$work/paper.hpp" "$src/firmware/arduino/omni_firmware/robot.hpp" <<'PY'
import re, sys
def numbers(path):
    text = open(path).read()
    body = text[text.index("firmware_config()"):]
    return [float(x[:-1]) for x in re.findall(r"-?[0-9]+\.[0-9]*(?:e-?[0-9]+)?f", body)]
a, b = numbers(sys.argv[1]), numbers(sys.argv[2])
print(a, b)
# 6 settings, the twist map's 9, the odometry map's 9, the motion settings' 9.
sys.exit(0 if len(a) == 33 and all(abs(x - y) <= 1e-6 * max(1, abs(y)) for x, y in zip(a, b)) and len(a) == len(b) else 1)
PY
echo "$passed passed, $failed failed"
test "$failed" -eq 0
