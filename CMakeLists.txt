cmake_minimum_required(VERSION 3.25)
project(omnibench VERSION 0.1.0
  DESCRIPTION "Simulator and test bench for three-omni-wheel mobile robots"
  LANGUAGES CXX)

set(OMNI_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(OMNI_BUILD_TESTS "Build the GoogleTest suites" ${OMNI_TOP_LEVEL})
option(OMNI_BUILD_APPS "Build the command-line apps" ${OMNI_TOP_LEVEL})
option(OMNI_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${OMNI_TOP_LEVEL})
option(OMNI_WARNINGS_AS_ERRORS "Treat compiler warnings on project code as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Warnings for project code only; third-party headers come in as SYSTEM through imported targets.
add_library(omni_warnings INTERFACE)
add_library(omni::warnings ALIAS omni_warnings)
target_compile_options(omni_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  $<$<BOOL:${OMNI_WARNINGS_AS_ERRORS}>:-Werror>
  # g++ 12 at -O2/-O3 reports impossible overlapping memcpy inside std::string's operator+ (GCC bug
  # 105329, fixed in 13): a false positive that -Werror would turn into a build failure.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(Threads REQUIRED)
if(OMNI_BUILD_APPS OR OMNI_BUILD_TESTS)
  find_package(CLI11 REQUIRED CONFIG)
endif()

# omni_part(NAME name SOURCES ... [PUBLIC deps ...] [PRIVATE deps ...]): one library per part
# (DESIGN.md), omni_<name> with the alias omni::<name>, linking only the parts the layering allows.
function(omni_part)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(omni_${ARG_NAME} ${ARG_SOURCES})
  add_library(omni::${ARG_NAME} ALIAS omni_${ARG_NAME})
  target_include_directories(omni_${ARG_NAME} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
  target_link_libraries(omni_${ARG_NAME} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} omni::warnings)
  target_compile_features(omni_${ARG_NAME} PUBLIC cxx_std_20)
endfunction()

# core: SE(2) and omni kinematics (Eigen only).
omni_part(NAME core
  SOURCES src/core/checks.cpp src/core/random.cpp src/core/se2.cpp src/core/kinematics.cpp
          src/core/odometry.cpp
  PUBLIC Eigen3::Eigen)

# firmware: header-only, portable (C++11, no heap, no exceptions, no standard library containers).
add_library(omni_firmware INTERFACE)
add_library(omni::firmware ALIAS omni_firmware)
target_include_directories(omni_firmware INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)

# plant: the simulated robot (the only part that links Box2D).
find_package(box2d 2.4 REQUIRED CONFIG)
omni_part(NAME plant
  SOURCES src/plant/dc_motor.cpp src/plant/firmware_bridge.cpp src/plant/hall_encoder.cpp
          src/plant/omni_plant.cpp src/plant/robot_config.cpp src/plant/sim_robot.cpp
  PUBLIC omni::core omni::firmware
  PRIVATE box2d::box2d)

# link: how the bench talks to a robot. The interface is header-only (core and firmware messages);
# the in-process simulator link is a target of its own, so the bench never links the plant.
add_library(omni_link INTERFACE)
add_library(omni::link ALIAS omni_link)
target_include_directories(omni_link INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(omni_link INTERFACE omni::core omni::firmware)

omni_part(NAME sim_link
  SOURCES src/link/sim_link.cpp
  PUBLIC omni::link omni::plant)

# bench: scenarios, metrics, reports (core and the RobotLink interface only).
omni_part(NAME bench
  SOURCES src/bench/experiment.cpp src/bench/kinematics_check.cpp src/bench/metrics.cpp
          src/bench/paper_report.cpp src/bench/run_output.cpp src/bench/runner.cpp
          src/bench/scenario.cpp src/bench/sweep.cpp
  PUBLIC omni::core omni::link
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)

# config: robot files (YAML). Files are read only at the edge: apps and tests use this part.
find_package(yaml-cpp REQUIRED CONFIG)
omni_part(NAME config
  SOURCES src/config/robot_file.cpp src/config/scenario_file.cpp
  PUBLIC omni::plant omni::bench
  PRIVATE yaml-cpp)
# Shipped robots/ and scenarios/ are found here unless $OMNI_DATA_DIR says otherwise.
target_compile_definitions(omni_config PRIVATE OMNI_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}")

if(OMNI_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(OMNI_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(OMNI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
