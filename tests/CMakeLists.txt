find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

# omni_tool(VAR PROGRAM): VAR is the program's path. Where it is missing, configuring does not fail
# (unless OMNI_REQUIRE_TEST_TOOLS, on in CI): VAR is then a command that says so and exits 77, and the
# tests that run it carry SKIP_RETURN_CODE 77, so ctest lists them as not run, never as passed.
option(OMNI_REQUIRE_TEST_TOOLS "Fail the configure step when a test's tool (avr-g++, unshare, xvfb-run) is missing" OFF)
function(omni_tool VAR PROGRAM)
  find_program(${VAR}_PATH ${PROGRAM})
  if(${VAR}_PATH)
    set(${VAR} ${${VAR}_PATH} PARENT_SCOPE)
    set(${VAR}_FOUND ON PARENT_SCOPE)
  elseif(OMNI_REQUIRE_TEST_TOOLS)
    message(FATAL_ERROR "${PROGRAM} is missing (bash scripts/setup.sh installs it)")
  else()
    message(STATUS "${PROGRAM} not found: the tests that need it will be skipped")
    set(${VAR} bash ${CMAKE_CURRENT_SOURCE_DIR}/skip_missing.sh ${PROGRAM} PARENT_SCOPE)
    set(${VAR}_FOUND OFF PARENT_SCOPE)
  endif()
endfunction()

# omni_add_gtest(NAME name SOURCES ... LIBS ... [LABELS ...]): one gtest executable, its tests
# discovered at test time (so sanitizer and cross builds behave), labelled "unit" unless told.
function(omni_add_gtest)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock
                                            omni::warnings)
  gtest_discover_tests(${ARG_NAME} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

omni_add_gtest(NAME core_test
  SOURCES core/se2_test.cpp core/kinematics_test.cpp core/odometry_test.cpp
  LIBS omni::core)

omni_add_gtest(NAME firmware_test
  SOURCES firmware/velocity_pi_test.cpp firmware/speed_estimator_test.cpp
          firmware/twist_map_test.cpp firmware/firmware_core_test.cpp firmware/serial_codec_test.cpp
          firmware/dead_reckoning_test.cpp firmware/motion_mode_test.cpp
          firmware/controller_hooks_test.cpp
  LIBS omni::firmware omni::core)

omni_add_gtest(NAME motion_test
  SOURCES motion/bang_bang_test.cpp motion/pose_trajectory_test.cpp motion/path_test.cpp
  LIBS omni::motion omni::core)

omni_add_gtest(NAME plant_test
  SOURCES plant/box_lcp_test.cpp plant/sim_world_test.cpp plant/ball_test.cpp plant/dc_motor_test.cpp
          plant/hall_encoder_test.cpp plant/sim_robot_test.cpp
          plant/robot_config_test.cpp plant/robot_warnings_test.cpp plant/free_parameters_test.cpp
          plant/controllers_test.cpp plant/team_tally_test.cpp
  LIBS omni::plant)

omni_add_gtest(NAME ondemand_test
  SOURCES ondemand/library_test.cpp
  LIBS omni::ondemand omni::lcmtypes)
target_include_directories(ondemand_test SYSTEM PRIVATE
  $<TARGET_PROPERTY:PkgConfig::NLOPT,INTERFACE_INCLUDE_DIRECTORIES>
  $<$<BOOL:${OMNI_BUILD_AVR}>:$<TARGET_PROPERTY:PkgConfig::SIMAVR,INTERFACE_INCLUDE_DIRECTORIES>>)
target_compile_definitions(ondemand_test PRIVATE $<$<BOOL:${OMNI_BUILD_AVR}>:OMNI_HAVE_AVR>)

omni_add_gtest(NAME link_test
  SOURCES link/lcm_codec_test.cpp link/lcm_link_test.cpp link/log_replay_test.cpp link/pacer_test.cpp
  LIBS omni::lcm_link omni::sim_node omni::bench)

omni_add_gtest(NAME config_test
  SOURCES config/robot_file_test.cpp config/scenario_file_test.cpp config/measurements_file_test.cpp
          config/robot_file_warnings_test.cpp
          config/scenario_warnings_test.cpp
  LIBS omni::config)
target_compile_definitions(config_test PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

omni_add_gtest(NAME bench_test
  SOURCES bench/kinematics_check_test.cpp bench/metrics_test.cpp bench/experiment_test.cpp
          bench/sweep_test.cpp bench/run_table_test.cpp bench/fault_link_test.cpp bench/csv_replay_test.cpp
          bench/run_output_test.cpp bench/motion_reference_test.cpp
          bench/pose_estimator_test.cpp bench/path_distance_test.cpp bench/odometry_calibration_test.cpp
          bench/expectations_test.cpp
  LIBS omni::bench omni::sim_link omni::config)
target_compile_definitions(bench_test PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

omni_add_gtest(NAME rig_test
  SOURCES rig/rig_test.cpp rig/budget_test.cpp rig/calibration_test.cpp rig/team_test.cpp
          rig/lcm_team_test.cpp
  LIBS omni::rig omni::sim_node omni::config)
target_compile_definitions(rig_test PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

omni_add_gtest(NAME fit_test
  SOURCES fit/fit_test.cpp
  LIBS omni::fit omni::sim_link omni::sim_node
  LABELS fit)
target_compile_definitions(fit_test PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

omni_add_gtest(NAME sysid_test
  SOURCES fit/sysid_test.cpp
  LIBS omni::fit omni::sim_link
  LABELS fit)

# omni_add_gtest's, with the tests named view.<Suite>.<test>, so that ctest -R view runs all of
# omni-view's tests (the library's and viewer.screenshot).
add_executable(view_test view/view_model_test.cpp view/playback_test.cpp view/scenario_list_test.cpp
                         view/tick_source_test.cpp view/viewed_robot_test.cpp)
target_link_libraries(view_test PRIVATE omni::view omni::sim_node omni::config GTest::gtest_main
                                        GTest::gmock omni::warnings)
target_compile_definitions(view_test PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(view_test DISCOVERY_MODE PRE_TEST TEST_PREFIX view. PROPERTIES LABELS unit)

# The layering of DESIGN.md's table on every include of include/ and src/ (and a self-test that a bench
# file including a plant header is caught).
add_test(NAME unit.layering COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_check.py
         ${PROJECT_SOURCE_DIR})
set_tests_properties(unit.layering PROPERTIES LABELS unit)

# The firmware headers as the Arduino build sees them: C++11, no exceptions, no RTTI, and no C++
# standard library headers at all (-nostdinc++), so a container or <cmath> would not compile.
add_executable(firmware_portable_check firmware/portable_cxx11_check.cpp)
target_link_libraries(firmware_portable_check PRIVATE omni::firmware omni::motion omni::warnings)
target_include_directories(firmware_portable_check PRIVATE ${PROJECT_SOURCE_DIR}/examples/own-controller)
set_target_properties(firmware_portable_check PROPERTIES
  CXX_STANDARD 11 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(firmware_portable_check PRIVATE -fno-exceptions -fno-rtti -nostdinc++)
add_test(NAME firmware.portable_cxx11 COMMAND firmware_portable_check)
set_tests_properties(firmware.portable_cxx11 PROPERTIES LABELS unit)

# The sketch's robot numbers against the core; the sketch includes the firmware as "src/omni/...",
# its place in an Arduino sketch folder: a link makes that path resolve here too.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/arduino_include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include ${CMAKE_CURRENT_BINARY_DIR}/arduino_include/src SYMBOLIC)
omni_add_gtest(NAME arduino_robot_test
  SOURCES firmware/arduino_robot_test.cpp
  LIBS omni::core omni::plant)
target_include_directories(arduino_robot_test PRIVATE
  ${PROJECT_SOURCE_DIR}/firmware/arduino/omni_firmware ${CMAKE_CURRENT_BINARY_DIR}/arduino_include)

# The tests that keep wall-clock time (real-time robots, lcm-logger's queue) and the one that keeps
# both cores busy (avr.agreement) hold RESOURCE_LOCK wall_clock, so ctest --parallel never runs them
# together: a real-time run starved by the emulation lost its first tick in one CI run of three.
# The sketch's own ELF on simavr's ATmega2560, joined to the plant (label avr, in the default suite).
if(OMNI_BUILD_AVR AND OMNI_SKETCH_ELF)
  omni_add_gtest(NAME avr_test
    SOURCES avr/avr_link_test.cpp
    LIBS omni::avr
    LABELS avr)
  # pins.hpp and robot.hpp from the sketch folder (robot.hpp includes the firmware core as the sketch
  # folder holds it, src/omni/...: the arduino_include link above resolves that).
  target_include_directories(avr_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/avr/stub
                             ${PROJECT_SOURCE_DIR}/firmware/arduino/omni_firmware
                             ${CMAKE_CURRENT_BINARY_DIR}/arduino_include)
  add_dependencies(avr_test omni_sketch_elf)
  if(OMNI_BUILD_APPS)
    # The shipped scenarios on the board against the host build, metric by metric. track-circle is
    # not among them: at 0.6 m/s the lap's end on the floor differs (final heading 5.6 deg on the
    # board, 1.1 deg on the host; docs/arduino.md, "Agreement"). Nor are track-figure8 and the
    # onboard cases, whose segments end on the first tick within a tolerance that the last
    # millimetres' creep (one encoder count a tick) crosses on a tick of luck, and whose metrics are
    # taken at that tick: figure8's camera case ends its lap 15 ticks earlier on the board (2 mm
    # nearer after 24 s), where the estimate's heading error swings 0.045-0.94 deg from tick to tick
    # (0.72 board / 0.045 host, 0.504 allowed; at the same tick 0.72 / 0.89); goto-square onboard
    # sits 1.05-1.14 cm from a corner for 7-8 s on one build and 0.99 cm on the other (RMS
    # 0.0407 / 0.0500, 0.0093 apart of 0.0100), and so does its bench-tracked case on the same board
    # with no onboard code (0.0457 / 0.0500). That bench-tracked case, odometry, is of the same kind:
    # a corner ends if the estimate is within 1 cm and 1 deg when the plan runs out, passing the
    # corner (0.74 cm and 0.94 deg on the host at corner 2), else the robot overshoots 7.7 cm and
    # creeps back through the wheels' deadband for 15 s more; a firmware core of other machine
    # code (the controller hooks of #22: tick cycles 33527 -> 33513 on average) ended corner 2 on
    # the first pass on the board (2.55 s, host 17.34 s; duration 53.82 / 69.18 s). The onboard
    # modes are compared where the comparison is well posed, at the same ticks: avr.onboard_modes
    # below; goto-square's camera case, which does not creep, is compared here.
    add_test(NAME avr.agreement
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/avr/agreement.py --skip-case onboard
              --skip-case goto-square:odometry
              $<TARGET_FILE_DIR:omni-bench>
              sec42-kinematics table1-pi-tuning table2-repeatability table3-limits fig9-forward
              fig10-manoeuvre goto-square intercept-ball)
    # Label slow: 220 s in release, 565 s under the sanitizers; the asan preset leaves it out (its
    # board and firmware run under ASan in the other avr tests), the release suite runs it.
    set_tests_properties(avr.agreement PROPERTIES LABELS "avr;slow" TIMEOUT 600 RESOURCE_LOCK wall_clock
      PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
    # A goto planned and tracked by the sketch itself (tracker robot, its goto mode) reaches its
    # corners within their 2 cm on the board and in the host build, and agrees with the host build
    # within avr.agreement's bands.
    add_test(NAME avr.onboard_goto
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/avr/agreement.py --reach 0.02
              $<TARGET_FILE_DIR:omni-bench> ${CMAKE_CURRENT_SOURCE_DIR}/avr/goto-onboard.yaml)
    set_tests_properties(avr.onboard_goto PROPERTIES LABELS avr TIMEOUT 120 RESOURCE_LOCK wall_clock
      PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
    # Every onboard motion mode (goto, path, circle, figure-eight) on the board against the host
    # build, each segment ended by its duration so that every metric is taken at the same ticks.
    add_test(NAME avr.onboard_modes
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/avr/agreement.py
              $<TARGET_FILE_DIR:omni-bench> ${CMAKE_CURRENT_SOURCE_DIR}/avr/onboard-timed.yaml)
    set_tests_properties(avr.onboard_modes PROPERTIES LABELS avr TIMEOUT 180 RESOURCE_LOCK wall_clock
      PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
    # A sketch built for another robot is refused with both values (read from the board's RAM).
    add_test(NAME avr.other_sketch
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/avr/other_sketch_test.sh $<TARGET_FILE_DIR:omni-bench>
              ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/avr_other_sketch)
    set_tests_properties(avr.other_sketch PROPERTIES LABELS avr TIMEOUT 300
      PASS_REGULAR_EXPRESSION "[0-9]+ passed, 0 failed")
    # A run folder keeps the firmware that ran and reruns from it.
    add_test(NAME avr.run_folder
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/avr/run_folder_test.sh $<TARGET_FILE_DIR:omni-bench>
              ${CMAKE_CURRENT_BINARY_DIR}/avr_run_folder)
    set_tests_properties(avr.run_folder PROPERTIES LABELS avr TIMEOUT 120
      PASS_REGULAR_EXPRESSION "[0-9]+ passed, 0 failed")
    # On the bus: omni-sim --avr in lockstep, and the hardware path through a pseudo-terminal.
    omni_tool(OMNI_UNSHARE_AVR unshare)
    add_test(NAME avr.bus
      COMMAND ${OMNI_UNSHARE_AVR} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/avr/avr_bus_test.sh
              $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/avr_bus)
    set_tests_properties(avr.bus PROPERTIES LABELS avr TIMEOUT 180 SKIP_RETURN_CODE 77 RESOURCE_LOCK wall_clock
      PASS_REGULAR_EXPRESSION "[0-9]+ passed, 0 failed")
  endif()
elseif(OMNI_REQUIRE_TEST_TOOLS)
  message(FATAL_ERROR "simavr or avr-g++ is missing (bash scripts/setup.sh installs them)")
else()
  add_test(NAME avr.simavr_missing COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/skip_missing.sh
           "simavr (libsimavr-dev, libelf-dev) or avr-g++")
  set_tests_properties(avr.simavr_missing PROPERTIES LABELS avr SKIP_RETURN_CODE 77)
endif()

# The sketch built for the ATmega2560 with Debian's avr-gcc and Arduino core.
omni_tool(OMNI_AVR_GXX avr-g++)
if(OMNI_AVR_GXX_FOUND)
  set(OMNI_ARDUINO_BUILD bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/arduino_build.sh)
else()
  set(OMNI_ARDUINO_BUILD ${OMNI_AVR_GXX})
endif()
add_test(NAME firmware.arduino_mega_build
  COMMAND ${OMNI_ARDUINO_BUILD} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/arduino_build)
set_tests_properties(firmware.arduino_mega_build PROPERTIES LABELS unit TIMEOUT 300
  SKIP_RETURN_CODE 77)

if(OMNI_BUILD_APPS)
  omni_add_gtest(NAME omni_bench_cli_test
    SOURCES apps/omni_bench_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS cli)
  target_compile_definitions(omni_bench_cli_test PRIVATE
    OMNI_BENCH_EXE="$<TARGET_FILE:omni-bench>" OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(omni_bench_cli_test omni-bench)

  # The speed-up script runs (a tiny pair) and finds the two summaries equal.
  add_test(NAME cli.sweep_speedup_script
    COMMAND ${CMAKE_COMMAND} -E env OMNI_BENCH=$<TARGET_FILE:omni-bench>
            bash ${PROJECT_SOURCE_DIR}/scripts/sweep-speedup.sh 4 1)
  set_tests_properties(cli.sweep_speedup_script PROPERTIES LABELS cli TIMEOUT 120
    PASS_REGULAR_EXPRESSION "pair 1: speed-up [0-9.]+x wall; summaries identical")

  # tools/plot_run.py: walls, text columns, long runs thinned, titles (Debian's python3-matplotlib).
  add_test(NAME cli.plot_run
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/plot_test.py ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/plot_run)
  set_tests_properties(cli.plot_run PROPERTIES LABELS cli TIMEOUT 120)

  # tools/plot_fit.py: a fit folder's before/after figures, long replays thinned, bad folders refused.
  add_test(NAME cli.plot_fit
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/fit_plot_test.py ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/plot_fit)
  set_tests_properties(cli.plot_fit PROPERTIES LABELS cli TIMEOUT 120)

  # expect: bands as a CI gate: run/sweep --check exit codes, JUnit reports valid against their schema.
  omni_tool(OMNI_XMLLINT xmllint)
  add_test(NAME cli.team_run
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/team_run_test.sh $<TARGET_FILE_DIR:omni-bench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/team_run)
  set_tests_properties(cli.team_run PROPERTIES LABELS cli TIMEOUT 120)

  add_test(NAME cli.gate
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/gate_test.sh ${OMNI_XMLLINT_PATH} $<TARGET_FILE_DIR:omni-bench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/gate)
  set_tests_properties(cli.gate PROPERTIES LABELS cli TIMEOUT 180 SKIP_RETURN_CODE 77)

  # The install as a user gets it, and examples/own-controller built and tested against it
  # (docs/install.md, docs/own-controller.md). Its build takes both cores: wall_clock.
  add_test(NAME install.package
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR}
            ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
  set_tests_properties(install.package PROPERTIES LABELS install TIMEOUT 900
    RESOURCE_LOCK wall_clock PASS_REGULAR_EXPRESSION "1 passed, 0 failed")
  add_test(NAME install.deb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/deb_test.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(install.deb PROPERTIES LABELS install TIMEOUT 900
    PASS_REGULAR_EXPRESSION "1 passed, 0 failed")

  # tools/plot_budget.py: a budget folder's bar chart, bad folders refused.
  add_test(NAME cli.plot_budget
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/budget_plot_test.py ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/plot_budget)
  set_tests_properties(cli.plot_budget PROPERTIES LABELS cli TIMEOUT 120)

  # A long run in constant memory: half an hour in the default suite, five hours under the soak
  # label (ctest --preset soak). Not in a sanitizer build, where the shadow memory and ASan's
  # quarantine are most of a process's peak (200 MB for what takes 11 MB): the bound is a release
  # build's.
  if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    add_test(NAME cli.memory_half_hour
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/memory_test.py
              $<TARGET_FILE_DIR:omni-bench> ${CMAKE_CURRENT_BINARY_DIR}/memory_half_hour 0.5 100)
    set_tests_properties(cli.memory_half_hour PROPERTIES LABELS cli TIMEOUT 300)
    add_test(NAME soak.memory_five_hours
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/memory_test.py
              $<TARGET_FILE_DIR:omni-bench> ${CMAKE_CURRENT_BINARY_DIR}/memory_five_hours 5 100)
    set_tests_properties(soak.memory_five_hours PROPERTIES LABELS soak TIMEOUT 1800)
    # The fit's speed script runs (three 10 s records) and finds the --jobs 1 and --jobs 2 fitted
    # robots identical. A release build's: the fit replays the records some 800 times.
    add_test(NAME cli.fit_speed_script
      COMMAND ${CMAKE_COMMAND} -E env OMNI_BENCH=$<TARGET_FILE:omni-bench>
              bash ${PROJECT_SOURCE_DIR}/scripts/fit-speed.sh 1)
    set_tests_properties(cli.fit_speed_script PROPERTIES LABELS cli TIMEOUT 300
      PASS_REGULAR_EXPRESSION "speed-up [0-9.]+x wall; fitted robots identical")
  endif()

  # Every shipped scenario's metrics against the stored table (tests/golden/run_all.sh).
  add_test(NAME cli.golden_metrics
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/run_all.sh $<TARGET_FILE_DIR:omni-bench>
            ${CMAKE_CURRENT_SOURCE_DIR}/golden ${CMAKE_CURRENT_BINARY_DIR}/golden)
  set_tests_properties(cli.golden_metrics PROPERTIES LABELS cli TIMEOUT 120)

  # A sweep's runs batched in one Box2D world per thread give the sweep of a world per run, byte
  # for byte: every shipped scenario, and a robot with walls (tests/apps/batch_sweep_test.sh).
  add_test(NAME cli.batch_sweep
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/batch_sweep_test.sh $<TARGET_FILE_DIR:omni-bench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/batch_sweep)
  set_tests_properties(cli.batch_sweep PROPERTIES LABELS cli TIMEOUT 300)

  # A sweep in shards (1, 2, 3, 7 and 4 by GNU parallel) merged is the unsharded sweep byte for byte;
  # bad shards refused; a killed shard resumed; Slurm's and Kubernetes' variables
  # (tests/apps/shard_sweep_test.sh).
  omni_tool(OMNI_PARALLEL parallel)
  add_test(NAME cli.shard_sweep
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/shard_sweep_test.sh $<TARGET_FILE_DIR:omni-bench>
            ${CMAKE_CURRENT_BINARY_DIR}/shard_sweep ${OMNI_PARALLEL})
  set_tests_properties(cli.shard_sweep PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)

  # A job array of 4 shards and a dependent merge job on a single-node Slurm started on this
  # machine (scripts/slurm-local.sh; root): label cluster, outside the default suite
  # (ctest --preset cluster; .ci/run runs it).
  add_test(NAME cluster.slurm_sweep
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_sweep_test.sh $<TARGET_FILE_DIR:omni-bench>
            ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_sweep)
  set_tests_properties(cluster.slurm_sweep PROPERTIES LABELS cluster TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL ON)

  # Real processes over real UDP multicast, in a private network namespace each (needs root).
  omni_tool(OMNI_UNSHARE unshare)
  add_test(NAME lcm.cross_process
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lcm_cross_process_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/lcm_cross_process)
  set_tests_properties(lcm.cross_process PROPERTIES LABELS lcm TIMEOUT 240 SKIP_RETURN_CODE 77
    RESOURCE_LOCK wall_clock)
  # The same table over LCM in lockstep against omni-sim.
  add_test(NAME lcm.golden_metrics
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lcm_golden_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lcm_golden)
  set_tests_properties(lcm.golden_metrics PROPERTIES LABELS lcm TIMEOUT 180 SKIP_RETURN_CODE 77)
  add_test(NAME lcm.hardware_path
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/hardware_path_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/hardware_path)
  set_tests_properties(lcm.hardware_path PROPERTIES LABELS lcm TIMEOUT 90 SKIP_RETURN_CODE 77
    RESOURCE_LOCK wall_clock)
  # A team's world: omni-sim --world against the bench, in lockstep (equal to in process) and real time.
  add_test(NAME lcm.team_world
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lcm_team_world_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lcm_team_world)
  set_tests_properties(lcm.team_world PROPERTIES LABELS lcm TIMEOUT 180 SKIP_RETURN_CODE 77
    RESOURCE_LOCK wall_clock)
  # Ten minutes; outside the default set (the test presets exclude the label): ctest --preset soak.
  add_test(NAME soak.lcm_lockstep_loss
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/soak_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/soak)
  set_tests_properties(soak.lcm_lockstep_loss PROPERTIES LABELS soak TIMEOUT 1800 SKIP_RETURN_CODE 77)
  if(TARGET omni-view)
    omni_tool(OMNI_XVFB_RUN xvfb-run)
    if(NOT OMNI_XVFB_RUN_FOUND)
      set(OMNI_UNSHARE_FOR_VIEWER ${OMNI_XVFB_RUN})
    else()
      set(OMNI_UNSHARE_FOR_VIEWER ${OMNI_UNSHARE})
    endif()
    add_test(NAME viewer.screenshot
      COMMAND ${OMNI_UNSHARE_FOR_VIEWER} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/viewer_test.sh
              $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/viewer)
    # Its runs are paced by the wall clock (and it watches real-time omni-sim): not beside the other
    # wall-clock tests (a team's movers had not moved far enough once under a parallel LCM test).
    set_tests_properties(viewer.screenshot PROPERTIES LABELS viewer TIMEOUT 240 SKIP_RETURN_CODE 77
      RESOURCE_LOCK wall_clock)
    # Mesa's GL driver (dlopen'd by libGL, unloaded before LeakSanitizer symbolises) leaks 112 bytes
    # at exit, reported from "<unknown module>", which no suppression can name. Leak checking is off
    # for this one test under ASan; everything else (and the viewer's own model, view_test) keeps it.
    if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
      set_tests_properties(viewer.screenshot PROPERTIES
        ENVIRONMENT "ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=0")
    endif()
  endif()
  if(TARGET omni_lcmtypes_jar)
    add_test(NAME lcm.spy_starts
      COMMAND ${CMAKE_COMMAND} -E env OMNI_LCM_TYPES_JAR=${OMNI_LCM_TYPES_JAR}
              ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lcm_spy_test.sh
              ${PROJECT_SOURCE_DIR})
    set_tests_properties(lcm.spy_starts PROPERTIES LABELS lcm TIMEOUT 60 SKIP_RETURN_CODE 77)
  endif()
endif()

# The Python module (label python, docs/python.md): pytest against the build's omni-bench, and the
# checked-in stub against the built module (mypy's stubtest), with the interpreter of
# build/python-venv (scripts/setup.sh: Debian's python3 with the tests' packages).
if(OMNI_BUILD_PYTHON)
  set(OMNI_PYTHON_TEST_VENV ${PROJECT_SOURCE_DIR}/build/python-venv CACHE PATH
      "The virtual environment the Python tests run in (scripts/setup.sh makes it)")
  if(EXISTS ${OMNI_PYTHON_TEST_VENV}/bin/python)
    set(OMNI_PYTEST ${OMNI_PYTHON_TEST_VENV}/bin/python)
  elseif(OMNI_REQUIRE_TEST_TOOLS)
    message(FATAL_ERROR "${OMNI_PYTHON_TEST_VENV} is missing (bash scripts/setup.sh makes it)")
  else()
    message(STATUS "${OMNI_PYTHON_TEST_VENV} not found: the Python tests will be skipped")
    set(OMNI_PYTEST bash ${CMAKE_CURRENT_SOURCE_DIR}/skip_missing.sh "build/python-venv (bash scripts/setup.sh)")
  endif()
  set(OMNI_PYTHON_TEST_ENV PYTHONPATH=${OMNI_PYTHON_DIR} OMNI_BENCH=$<TARGET_FILE:omni-bench>
                           OMNI_SOURCE_DIR=${PROJECT_SOURCE_DIR} PYTHONDONTWRITEBYTECODE=1
                           MYPY_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mypy-cache)
  foreach(suite IN ITEMS module gym examples)
    add_test(NAME python.${suite}
      COMMAND ${CMAKE_COMMAND} -E env ${OMNI_PYTHON_TEST_ENV}
              ${OMNI_PYTEST} -m pytest -q -p no:cacheprovider -W error ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py)
    set_tests_properties(python.${suite} PROPERTIES LABELS python TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
  add_test(NAME python.stubs
    COMMAND ${CMAKE_COMMAND} -E env ${OMNI_PYTHON_TEST_ENV}
            ${OMNI_PYTEST} -m mypy.stubtest --mypy-config-file /dev/null
            --allowlist ${PROJECT_SOURCE_DIR}/python/stubtest-allowlist.txt omnibench._core)
  add_test(NAME python.types
    COMMAND ${CMAKE_COMMAND} -E env ${OMNI_PYTHON_TEST_ENV}
            ${OMNI_PYTEST} -m mypy --config-file /dev/null --strict -p omnibench)
  set_tests_properties(python.stubs python.types PROPERTIES LABELS python TIMEOUT 300 SKIP_RETURN_CODE 77)
  # pip install . (pyproject.toml) into a fresh environment, its build in this build tree.
  add_test(NAME python.pip_install
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python/pip_install_test.sh ${PROJECT_SOURCE_DIR}
            $<TARGET_FILE:omni-bench> ${CMAKE_CURRENT_BINARY_DIR}/pip-install)
  set_tests_properties(python.pip_install PROPERTIES LABELS python TIMEOUT 900
    PASS_REGULAR_EXPRESSION "ran [0-9]+ shipped scenarios to omni-bench's metrics.json, byte for byte")
endif()
