#!/usr/bin/env bash
# The install as a user gets it (ctest: install.package, label install): cmake --install into a
# fresh prefix; its contents; the installed omni-bench run from elsewhere finds the installed robots
# and scenarios (and OMNI_DATA_DIR over them); and examples/own-controller, an out-of-tree project,
# configured, built and tested against that prefix with find_package(omnibench): its own
# controller, its own scenarios, its own bands, its JUnit reports.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR CXX_COMPILER "CXX_FLAGS" "EXE_LINKER_FLAGS"
set -euo pipefail
build=$1 src=$2 cxx=$3 cxx_flags=${4:-} link_flags=${5:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAILED: $*"; exit 1; }

prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" > "$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
for f in bin/omni-bench bin/omni-sim bin/omni-bridge \
         lib/libomni_core.a lib/libomni_plant.a lib/libomni_bench.a lib/libomni_config.a lib/libomni_cli.a \
         include/omni/firmware/firmware_core.hpp include/omni/firmware/wheel_controller.hpp \
         include/omni/motion/body_controller.hpp include/omni/plant/controllers.hpp \
         include/omni/cli/bench_main.hpp include/omni/command_t.hpp \
         lib/cmake/omnibench/omnibenchConfig.cmake lib/cmake/omnibench/omnibenchConfigVersion.cmake \
         lib/cmake/omnibench/omnibenchTargets.cmake lib/cmake/omnibench/omnibenchScenarioTest.cmake \
         share/omnibench/robots/paper.yaml share/omnibench/scenarios/fig9-forward.yaml \
         share/omnibench/tools/plot_run.py share/doc/omnibench/README.md share/doc/omnibench/install.md; do
  [[ -f $prefix/$f ]] || fail "the install has no $f"
done
echo "install: $(find "$prefix" -type f | wc -l) files under the prefix, every one checked is there"

# The installed program, run from a folder with no omnibench in it, takes the installed robot.
mkdir "$tmp/elsewhere"
(cd "$tmp/elsewhere" && "$prefix/bin/omni-bench" run fig9-forward --out run > out.txt 2>&1) ||
  { cat "$tmp/elsewhere/out.txt"; fail "installed omni-bench run fig9-forward"; }
head -1 "$tmp/elsewhere/run/robot.yaml" | grep -qF "$prefix/share/omnibench/robots/paper.yaml" ||
  fail "the run's robot.yaml does not name the installed robot: $(head -1 "$tmp/elsewhere/run/robot.yaml")"
mkdir -p "$tmp/data/robots" "$tmp/data/scenarios"
cp "$prefix/share/omnibench/robots/paper.yaml" "$tmp/data/robots/"
cp "$prefix/share/omnibench/scenarios/fig9-forward.yaml" "$tmp/data/scenarios/"
(cd "$tmp/elsewhere" && OMNI_DATA_DIR=$tmp/data "$prefix/bin/omni-bench" run fig9-forward --out run2 > out2.txt 2>&1) ||
  { cat "$tmp/elsewhere/out2.txt"; fail "omni-bench with OMNI_DATA_DIR"; }
head -1 "$tmp/elsewhere/run2/robot.yaml" | grep -qF "$tmp/data/robots/paper.yaml" ||
  fail "OMNI_DATA_DIR was not taken: $(head -1 "$tmp/elsewhere/run2/robot.yaml")"
echo "installed omni-bench: robots from $prefix/share/omnibench, and from OMNI_DATA_DIR when set"

# The stock program does not know the example's controller, and says so.
set +e
"$prefix/bin/omni-bench" run fig9-forward --robot-config "$src/examples/own-controller/robots/pi-ff.yaml" \
  --out "$tmp/refused" > "$tmp/refused.txt" 2>&1
status=$?
set -e
[[ $status -eq 2 ]] || { cat "$tmp/refused.txt"; fail "a robot naming pi-ff exited $status on the stock omni-bench, not 2"; }
grep -q "firmware.wheel_controller: 'pi-ff' is not a controller this program knows" "$tmp/refused.txt" ||
  { cat "$tmp/refused.txt"; fail "the refusal does not name the controller"; }
echo "stock omni-bench: $(tail -1 "$tmp/refused.txt" | cut -c1-160)"

# The out-of-tree project against the install.
cp -r "$src/examples/own-controller" "$tmp/project"
cmake -S "$tmp/project" -B "$tmp/project/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$link_flags" > "$tmp/configure.log" 2>&1 ||
  { cat "$tmp/configure.log"; fail "the example project does not configure against the install"; }
cmake --build "$tmp/project/build" -j2 > "$tmp/build.log" 2>&1 ||
  { tail -40 "$tmp/build.log"; fail "the example project does not build against the install"; }
ctest --test-dir "$tmp/project/build" --output-on-failure > "$tmp/ctest.log" 2>&1 ||
  { cat "$tmp/ctest.log"; fail "the example project's tests"; }
grep -q "100% tests passed, 0 tests failed out of 4" "$tmp/ctest.log" || { cat "$tmp/ctest.log"; fail "not 4 of 4"; }
[[ -f $tmp/project/build/omnibench-runs/fig9-pi-sweep/sweep.json ]] || fail "the RUNS test wrote no sweep.json"
for report in table1-pi-ff fig9-pi-ff fig9-pi-sweep; do
  xml=$tmp/project/build/junit/$report.xml
  [[ -f $xml ]] || fail "no JUnit report $report.xml"
  xmllint --noout --schema "$src/tests/apps/junit.xsd" "$xml" 2> "$tmp/xmllint.txt" ||
    { cat "$tmp/xmllint.txt"; fail "$report.xml against the schema"; }
done
# The robot on record is the one that ran: its controller and parameter.
record=$tmp/project/build/omnibench-runs/fig9-pi-ff/robot.yaml
grep -q 'wheel_controller: "pi-ff"' "$record" || fail "the run's robot.yaml does not name pi-ff"
grep -q 'controller_params: {kff: 12.5}' "$record" || fail "the run's robot.yaml does not give kff"
echo "example project: configured, built and tested against the install; 4 of 4 passed"

# omnibench_add_scenario_test refuses bad arguments at configure time, naming them.
mkdir "$tmp/bad"
for call in "NAME a SCENARIO fig9-forward LINK usb|LINK must be sim, lcm or avr, not 'usb'" \
            "NAME a SCENARIO fig9-forward SEED -3|SEED must be a whole number from 0, not '-3'" \
            "NAME a SCENARIO missing/s.yaml|SCENARIO $tmp/bad/missing/s.yaml: no such file" \
            "NAME a SCENARIO fig9-forward ROBOTS r.yaml|unknown arguments ROBOTS;r.yaml" \
            "SCENARIO fig9-forward|NAME and SCENARIO are required" \
            "NAME a SCENARIO fig9-forwrd|SCENARIO fig9-forwrd: not a file and not a shipped one (shipped: ball-push, fig10-manoeuvre" \
            "NAME a SCENARIO fig9-forward COMMAND my-bnch|COMMAND my-bnch: not a target defined before this call" \
            "NAME a SCENARIO fig9-forward SEED|SEED given without a value" \
            "NAME a SCENARIO fig9-forward RUNS 0|RUNS must be a whole number from 1, not '0'"; do
  args=${call%%|*} expected=${call#*|}
  printf 'cmake_minimum_required(VERSION 3.25)\nproject(bad CXX)\nfind_package(omnibench CONFIG REQUIRED)\nenable_testing()\nomnibench_add_scenario_test(%s)\n' \
    "$args" > "$tmp/bad/CMakeLists.txt"
  if cmake -S "$tmp/bad" -B "$tmp/bad/build" -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/bad.log" 2>&1; then
    fail "omnibench_add_scenario_test($args) was accepted"
  fi
  tr -s ' \n' ' ' < "$tmp/bad.log" | grep -qF "$expected" || { cat "$tmp/bad.log"; fail "($args) did not say: $expected"; }
  rm -rf "$tmp/bad/build"
done
echo "omnibench_add_scenario_test: 9 bad calls refused at configure time, each naming its argument"
# A shipped robot by name and seed 0 reach the command line.
printf 'cmake_minimum_required(VERSION 3.25)\nproject(good CXX)\nfind_package(omnibench CONFIG REQUIRED)\nenable_testing()\nomnibench_add_scenario_test(NAME g SCENARIO fig9-forward ROBOT paper SEED 0)\n' \
  > "$tmp/bad/CMakeLists.txt"
cmake -S "$tmp/bad" -B "$tmp/bad/build" -DCMAKE_PREFIX_PATH="$prefix" > "$tmp/good.log" 2>&1 || { cat "$tmp/good.log"; fail "a good call"; }
(cd "$tmp/bad/build" && ctest -N -V) > "$tmp/good-n.txt"
grep -qF -- "\"--robot-config\" \"$prefix/share/omnibench/robots/paper.yaml\" \"--seed\" \"0\"" "$tmp/good-n.txt" ||
  { cat "$tmp/good-n.txt"; fail "ROBOT paper SEED 0 did not reach the command"; }
(cd "$tmp/bad/build" && ctest --output-on-failure > "$tmp/good-run.txt" 2>&1) && fail "a shipped scenario without bands passed --check"
grep -q "no expect: bands" "$tmp/good-run.txt" || { cat "$tmp/good-run.txt"; fail "the bandless scenario is not said"; }
echo "omnibench_add_scenario_test: a shipped robot by name and seed 0 reach the command; a bandless scenario fails"
grep -E "^ *[0-9]+/4 Test" "$tmp/ctest.log"
echo "1 passed, 0 failed"
