find_package(GTest REQUIRED CONFIG)
include(GoogleTest)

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
  LIBS omni::firmware omni::core)

omni_add_gtest(NAME plant_test
  SOURCES plant/dc_motor_test.cpp plant/hall_encoder_test.cpp plant/sim_robot_test.cpp
          plant/robot_config_test.cpp plant/robot_warnings_test.cpp
  LIBS omni::plant)

omni_add_gtest(NAME link_test
  SOURCES link/lcm_codec_test.cpp link/lcm_link_test.cpp link/log_replay_test.cpp
  LIBS omni::lcm_link omni::sim_node omni::bench)

omni_add_gtest(NAME config_test
  SOURCES config/robot_file_test.cpp config/scenario_file_test.cpp config/measurements_file_test.cpp
          config/scenario_warnings_test.cpp
  LIBS omni::config)
target_compile_definitions(config_test PRIVATE OMNI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

omni_add_gtest(NAME bench_test
  SOURCES bench/kinematics_check_test.cpp bench/metrics_test.cpp bench/experiment_test.cpp
          bench/sweep_test.cpp bench/fault_link_test.cpp bench/csv_replay_test.cpp
  LIBS omni::bench omni::sim_link)

omni_add_gtest(NAME view_test
  SOURCES view/view_model_test.cpp
  LIBS omni::core omni::link)

# The firmware headers as the Arduino build sees them: C++11, no exceptions, no RTTI, and no C++
# standard library headers at all (-nostdinc++), so a container or <cmath> would not compile.
add_executable(firmware_portable_check firmware/portable_cxx11_check.cpp)
target_link_libraries(firmware_portable_check PRIVATE omni::firmware omni::warnings)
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

# The sketch built for the ATmega2560 with Debian's avr-gcc and Arduino core.
find_program(OMNI_AVR_GXX avr-g++ REQUIRED)
add_test(NAME firmware.arduino_mega_build
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/arduino_build.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/arduino_build)
set_tests_properties(firmware.arduino_mega_build PROPERTIES LABELS unit TIMEOUT 300)

if(OMNI_BUILD_APPS)
  omni_add_gtest(NAME omni_bench_cli_test
    SOURCES apps/omni_bench_cli_test.cpp
    LIBS nlohmann_json::nlohmann_json
    LABELS cli)
  target_compile_definitions(omni_bench_cli_test PRIVATE
    OMNI_BENCH_EXE="$<TARGET_FILE:omni-bench>")
  add_dependencies(omni_bench_cli_test omni-bench)

  # The speed-up script runs (a tiny pair) and finds the two summaries equal.
  add_test(NAME cli.sweep_speedup_script
    COMMAND ${CMAKE_COMMAND} -E env OMNI_BENCH=$<TARGET_FILE:omni-bench>
            bash ${PROJECT_SOURCE_DIR}/scripts/sweep-speedup.sh 4 1)
  set_tests_properties(cli.sweep_speedup_script PROPERTIES LABELS cli TIMEOUT 120
    PASS_REGULAR_EXPRESSION "pair 1: speed-up [0-9.]+x wall; summaries identical")

  # Every shipped scenario's metrics against the stored table (tests/golden/run_all.sh).
  add_test(NAME cli.golden_metrics
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden/run_all.sh $<TARGET_FILE_DIR:omni-bench>
            ${CMAKE_CURRENT_SOURCE_DIR}/golden ${CMAKE_CURRENT_BINARY_DIR}/golden)
  set_tests_properties(cli.golden_metrics PROPERTIES LABELS cli TIMEOUT 120)

  # Real processes over real UDP multicast, in a private network namespace each (needs root).
  find_program(OMNI_UNSHARE unshare REQUIRED)
  add_test(NAME lcm.cross_process
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lcm_cross_process_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/lcm_cross_process)
  set_tests_properties(lcm.cross_process PROPERTIES LABELS lcm TIMEOUT 60)
  # The same table over LCM in lockstep against omni-sim.
  add_test(NAME lcm.golden_metrics
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/lcm_golden_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/lcm_golden)
  set_tests_properties(lcm.golden_metrics PROPERTIES LABELS lcm TIMEOUT 180)
  add_test(NAME lcm.hardware_path
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/hardware_path_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/hardware_path)
  set_tests_properties(lcm.hardware_path PROPERTIES LABELS lcm TIMEOUT 90)
  # Ten minutes; outside the default set (the test presets exclude the label): ctest --preset soak.
  add_test(NAME soak.lcm_lockstep_loss
    COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/soak_test.sh
            $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/soak)
  set_tests_properties(soak.lcm_lockstep_loss PROPERTIES LABELS soak TIMEOUT 1800)
  if(TARGET omni-view)
    find_program(OMNI_XVFB_RUN xvfb-run REQUIRED)
    add_test(NAME viewer.screenshot
      COMMAND ${OMNI_UNSHARE} -n bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/viewer_test.sh
              $<TARGET_FILE_DIR:omni-bench> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/viewer)
    set_tests_properties(viewer.screenshot PROPERTIES LABELS viewer TIMEOUT 240)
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
    set_tests_properties(lcm.spy_starts PROPERTIES LABELS lcm TIMEOUT 60)
  endif()
endif()
