#!/usr/bin/env bash
# Builds the Arduino sketch for the Mega 2560 with Debian's avr-gcc and Arduino core, as the Arduino
# IDE would (core, sketch, link), and reports flash and RAM use: proof that the firmware core that
# the simulator runs also goes on the robot. Usage: arduino_build.sh SOURCE_DIR WORK_DIR
set -euo pipefail
src=$1
work=$2
core=/usr/share/arduino/hardware/arduino/avr/cores/arduino
variant=/usr/share/arduino/hardware/arduino/avr/variants/mega
rm -rf "$work" && mkdir -p "$work/sketch" "$work/core"
# The sketch sees the firmware headers under src/, as the IDE wants them.
cp "$src"/firmware/arduino/omni_firmware/* "$work/sketch/"
mkdir -p "$work/sketch/src" && cp -r "$src/include/omni" "$work/sketch/src/"
flags=(-mmcu=atmega2560 -DF_CPU=16000000L -DARDUINO=10819 -DARDUINO_AVR_MEGA2560 -DARDUINO_ARCH_AVR
       -Os -ffunction-sections -fdata-sections -I"$core" -I"$variant")
cxxflags=(-std=gnu++11 -fno-exceptions -fno-rtti -fno-threadsafe-statics -Wall -Wextra -Werror)
for f in "$core"/*.c; do avr-gcc "${flags[@]}" -c "$f" -o "$work/core/$(basename "$f").o"; done
# DECIMAL_DIG: Debian's avr-gcc 5.4 defines it only from C++17 on; the core's WString.cpp needs it.
for f in "$core"/*.cpp; do avr-g++ "${flags[@]}" -std=gnu++11 -fno-exceptions -fno-threadsafe-statics -DDECIMAL_DIG=9 \
  -c "$f" -o "$work/core/$(basename "$f").o"; done
for f in "$core"/*.S; do avr-gcc "${flags[@]}" -x assembler-with-cpp -c "$f" -o "$work/core/$(basename "$f").o"; done
# Our code with warnings as errors (the Arduino core's own are not ours to fix).
avr-g++ "${flags[@]}" "${cxxflags[@]}" -x c++ -c "$work/sketch/omni_firmware.ino" -o "$work/sketch.o"
avr-gcc -mmcu=atmega2560 -Os -Wl,--gc-sections -o "$work/omni_firmware.elf" "$work/sketch.o" \
  "$work"/core/*.o -lm
avr-size -C --mcu=atmega2560 "$work/omni_firmware.elf" | tee "$work/size.txt"
# The Mega has 256 KiB of flash and 8 KiB of RAM.
flash=$(avr-size -A "$work/omni_firmware.elf" | awk '/^\.text/ {t=$2} /^\.data/ {d=$2} END {print t + d}')
ram=$(avr-size -A "$work/omni_firmware.elf" | awk '/^\.data/ {d=$2} /^\.bss/ {b=$2} END {print d + b}')
echo "flash ${flash} bytes, static RAM ${ram} bytes"
test "$flash" -lt 253952 && test "$ram" -lt 6144
echo "1 passed, 0 failed"
