#!/usr/bin/env bash
# A run on the emulated board keeps its firmware: the run folder holds firmware.elf and says what
# ran, reruns from it to the same metrics, and warns when rerun on something else; a firmware that
# cannot run leaves no terminal link behind. Usage: run_folder_test.sh BIN_DIR WORK_DIR
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/../apps/check_lib.sh"
bin=$1
work=$2
rm -rf "$work" && mkdir -p "$work"
"$bin/omni-bench" run fig9-forward --link avr --out "$work/run" --json > "$work/first.json" 2>"$work/first.err"
check "a run on the board writes its folder" test $? -eq 0
check "the folder keeps the firmware that ran" cmp "$work/run/firmware.elf" "$(dirname "$bin")/sketch/omni_firmware.elf"
check "metrics.json says the firmware was the sketch's ELF on the emulated board" \
  grep -q '"firmware": "the sketch.s own ELF .* on an emulated ATmega2560' "$work/run/metrics.json"
check "robot.yaml's first line says so too" bash -c "head -1 '$work/run/robot.yaml' | grep -q 'kept beside as firmware.elf'"
"$bin/omni-bench" run "$work/run/scenario.yaml" --link avr --elf "$work/run/firmware.elf" --json \
  > "$work/again.json" 2>"$work/again.err"
check "the folder reruns on its own firmware" test $? -eq 0
check "to the same metrics" python3 - "$work/first.json" "$work/again.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["cases"][0]["metrics"] for p in sys.argv[1:3])
sys.exit(0 if a == b and len(a) > 20 else 1)
PY
"$bin/omni-bench" run "$work/run/scenario.yaml" > /dev/null 2>"$work/sim.err"
check "rerun on the built-in simulator, it says the run was on the board and how to rerun it" \
  grep -q "this run folder's run was on the emulated board; \`--link avr --elf" "$work/sim.err"
"$bin/omni-fake-firmware" --link "$work/tty" --avr /proc/self/exe 2>"$work/fw.err"
check "omni-fake-firmware refuses a firmware that is not the AVR's (exit 2)" test $? -eq 2
check "and leaves no link behind" test ! -e "$work/tty"
# Bad input, each a clear refusal with exit 2.
"$bin/omni-bench" run fig9-forward --elf "$work/run/firmware.elf" > /dev/null 2>"$work/elf_alone.err"
check "--elf without --link avr is refused (exit 2)" test $? -eq 2
check "and says it goes with --link avr" grep -q "only with --link avr" "$work/elf_alone.err"
"$bin/omni-sim" --lockstep --avr /proc/self/exe --duration 1 2>"$work/sim_bad.err"
check "omni-sim --avr refuses a host ELF (exit 2)" test $? -eq 2
check "naming the processor it was built for" grep -q "another processor" "$work/sim_bad.err"
printf 'name: bad\nfirmware: {pwm_limit: 0}\n' > "$work/bad.yaml"
"$bin/omni-bench" sketch-config --robot-config "$work/bad.yaml" > "$work/bad.hpp" 2>"$work/bad.err"
check "sketch-config refuses a robot file the firmware cannot run (exit 2)" test $? -eq 2
check "naming the field" grep -q "pwm_limit" "$work/bad.err"
echo "$passed passed, $failed failed"
test "$failed" -eq 0
