add_executable(omni-bench omni-bench/main.cpp)
target_link_libraries(omni-bench PRIVATE omni::bench omni::config omni::sim_link omni::lcm_link
                                         CLI11::CLI11
                                         nlohmann_json::nlohmann_json
                                         omni::warnings)
set_target_properties(omni-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(omni-sim omni-sim/main.cpp)
target_link_libraries(omni-sim PRIVATE omni::sim_node omni::config CLI11::CLI11 omni::warnings)
set_target_properties(omni-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(omni-bridge omni-bridge/main.cpp)
target_link_libraries(omni-bridge PRIVATE omni::lcm_link omni::config CLI11::CLI11 omni::warnings)
set_target_properties(omni-bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(omni-fake-firmware omni-fake-firmware/main.cpp)
target_link_libraries(omni-fake-firmware PRIVATE omni::plant omni::config CLI11::CLI11 omni::warnings)
set_target_properties(omni-fake-firmware PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
