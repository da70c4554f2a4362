#!/usr/bin/env bash
# Builds the Arduino sketch for a robot of your own, without touching the shipped one: the sketch
# folder copied to OUT_DIR/sketch with a robot.hpp written from your robot file (`omni-bench
# sketch-config`), built for the Mega 2560 as ctest's firmware.arduino_mega_build does.
#   OUT_DIR/build/omni_firmware.elf   what --link avr --elf, omni-sim --avr and omni-fake-firmware --avr run
#   OUT_DIR/build/sketch/             the sketch folder with the firmware core in src/: open it in
#                                     the Arduino IDE and upload it to the robot
# Usage: scripts/build-sketch.sh ROBOT.yaml OUT_DIR   ($OMNI_BENCH: omni-bench, default the release build's)
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: scripts/build-sketch.sh ROBOT.yaml OUT_DIR" >&2
  exit 2
fi
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
robot=$1
out=$2
bench=${OMNI_BENCH:-$root/build/release/bin/omni-bench}
if [ ! -x "$bench" ]; then
  echo "build-sketch.sh: $bench not found: build first (bash scripts/build.sh release) or set OMNI_BENCH" >&2
  exit 2
fi
command -v avr-g++ >/dev/null || { echo "build-sketch.sh: avr-g++ is missing (bash scripts/setup.sh)" >&2; exit 2; }
rm -rf "$out/src" && mkdir -p "$out/src/firmware/arduino"
cp -r "$root/firmware/arduino/omni_firmware" "$out/src/firmware/arduino/"
ln -s "$root/include" "$out/src/include"
"$bench" sketch-config --robot-config "$robot" --out "$out/src/firmware/arduino/omni_firmware/robot.hpp"
bash "$root/tests/firmware/arduino_build.sh" "$out/src" "$out/build" > "$out/build.log" 2>&1 ||
  { tail -20 "$out/build.log" >&2; echo "build-sketch.sh: the build failed ($out/build.log)" >&2; exit 1; }
grep '^flash' "$out/build.log"
echo "the ELF: $out/build/omni_firmware.elf"
echo "the sketch for the Arduino IDE: $out/build/sketch"
