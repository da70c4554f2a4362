# libFuzzer targets (the fuzz preset: clang, ASan + UBSan). scripts/fuzz.sh builds and runs them
# from the committed seeds in fuzz/corpus/ and the shipped robots/ and scenarios/.
function(omni_fuzzer NAME)
  add_executable(${NAME} ${NAME}.cpp)
  target_link_libraries(${NAME} PRIVATE ${ARGN})
  target_link_options(${NAME} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${NAME} PRIVATE omni::warnings)
endfunction()

omni_fuzzer(fuzz_robot_file omni::config)
omni_fuzzer(fuzz_scenario_file omni::config)
omni_fuzzer(fuzz_serial_codec omni::plant)
omni_fuzzer(fuzz_lcm_command omni::sim_node)
omni_fuzzer(fuzz_lcm_log omni::lcm_link)
omni_fuzzer(fuzz_telemetry_csv omni::bench)
omni_fuzzer(fuzz_lcm_session omni::rig omni::config)
omni_fuzzer(fuzz_robot_session omni::sim_node)
omni_fuzzer(fuzz_bridge_session omni::serial_bridge)
omni_fuzzer(fuzz_metrics omni::bench)

# Writes the binary seeds (serial frames, LCM messages, a short LCM log) into a folder; its output
# is committed as fuzz/corpus/, rerun it when a message format changes.
add_executable(fuzz_make_seeds make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE omni::sim_node)
target_link_libraries(fuzz_make_seeds PRIVATE omni::warnings)
