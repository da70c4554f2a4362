find_package(benchmark REQUIRED CONFIG)
find_package(box2d 2.4 REQUIRED CONFIG)

add_executable(sim_step_benchmark sim_step_benchmark.cpp)
target_link_libraries(sim_step_benchmark PRIVATE omni::plant box2d::box2d benchmark::benchmark
                                                 omni::warnings)

add_executable(lcm_benchmark lcm_benchmark.cpp)
target_link_libraries(lcm_benchmark PRIVATE omni::sim_node benchmark::benchmark omni::warnings)

if(OMNI_BUILD_AVR AND OMNI_SKETCH_ELF)
  add_executable(avr_benchmark avr_benchmark.cpp)
  target_link_libraries(avr_benchmark PRIVATE omni::avr benchmark::benchmark omni::warnings)
  add_dependencies(avr_benchmark omni_sketch_elf)
endif()

add_executable(motion_benchmark motion_benchmark.cpp)
target_link_libraries(motion_benchmark PRIVATE omni::motion omni::bench omni::sim_link benchmark::benchmark
                                               omni::warnings)

add_executable(sweep_benchmark sweep_benchmark.cpp)
target_link_libraries(sweep_benchmark PRIVATE omni::rig omni::config omni::bench benchmark::benchmark omni::warnings)
