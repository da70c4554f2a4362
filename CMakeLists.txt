cmake_minimum_required(VERSION 3.25)
project(omnibench VERSION 0.1.0
  DESCRIPTION "Simulator and test bench for three-omni-wheel mobile robots"
  LANGUAGES CXX)

set(OMNI_TOP_LEVEL ${PROJECT_IS_TOP_LEVEL})
option(OMNI_BUILD_TESTS "Build the GoogleTest suites" ${OMNI_TOP_LEVEL})
option(OMNI_BUILD_APPS "Build the command-line apps" ${OMNI_TOP_LEVEL})
option(OMNI_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${OMNI_TOP_LEVEL})
option(OMNI_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(OMNI_WARNINGS_AS_ERRORS "Treat compiler warnings on project code as errors" OFF)

# python: the module omnibench (pybind11; docs/python.md), on where Python's headers and pybind11
# are. Debian's pybind11-dev and python3-numpy are for Debian's interpreter: it is taken first.
# The module is a shared object that links the parts' static libraries, so they are built as
# position-independent code (with -fno-semantic-interposition, GCC, so that the code is as
# inlined as in an executable: no number moves, the golden metrics say so).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 QUIET COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
set(OMNI_PYTHON_DEFAULT OFF)
if(Python3_FOUND AND pybind11_FOUND AND OMNI_TOP_LEVEL)
  set(OMNI_PYTHON_DEFAULT ON)
endif()
option(OMNI_BUILD_PYTHON "Build the Python module omnibench (needs pybind11-dev, python3-dev)" ${OMNI_PYTHON_DEFAULT})
if(OMNI_BUILD_PYTHON)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(FATAL_ERROR "OMNI_BUILD_PYTHON is on but Python's headers or pybind11 were not found "
                        "(Debian: python3-dev pybind11-dev; bash scripts/setup.sh installs them)")
  endif()
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

# Every library installed and exported as omni::<name> (docs/install.md); what they link privately
# is found for the user by omnibenchConfig.cmake.
set(OMNI_EXPORTED_TARGETS "")
macro(omni_export target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND OMNI_EXPORTED_TARGETS ${target})
endmacro()

# Warnings for project code only; third-party headers come in as SYSTEM through imported targets.
add_library(omni_warnings INTERFACE)
add_library(omni::warnings ALIAS omni_warnings)
target_compile_options(omni_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  $<$<BOOL:${OMNI_WARNINGS_AS_ERRORS}>:-Werror>
  # g++ 12 at -O2/-O3 reports impossible overlapping memcpy inside std::string's operator+ (GCC bug
  # 105329, fixed in 13): a false positive that -Werror would turn into a build failure.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>
  # g++ 12 with the sanitizers reports std::optional<double>'s payload as maybe uninitialized when
  # value_or() is inlined (GCC bug 80635, the optional's engaged flag not followed): a false positive.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-maybe-uninitialized>
  # A unity build (the asan preset's) includes each .cpp into one file, so g++ takes a type of a
  # .cpp's anonymous namespace used by a member of a class for one declared in a header
  # (-Wsubobject-linkage: MetricsAccumulator::Impl, run_case_async's coroutine frame); each is in
  # one translation unit still.
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<BOOL:${CMAKE_UNITY_BUILD}>>:-Wno-subobject-linkage>)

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
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(omni_${ARG_NAME} PUBLIC ${ARG_PUBLIC}
                        PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:omni::warnings>)
  target_compile_features(omni_${ARG_NAME} PUBLIC cxx_std_20)
  omni_export(omni_${ARG_NAME} ${ARG_NAME})
  set(OMNI_EXPORTED_TARGETS ${OMNI_EXPORTED_TARGETS} PARENT_SCOPE)
endfunction()

# omni_interface_part(NAME name [LINK deps ...]): a header-only part, omni::<name>.
function(omni_interface_part)
  cmake_parse_arguments(ARG "" "NAME" "LINK" ${ARGN})
  add_library(omni_${ARG_NAME} INTERFACE)
  add_library(omni::${ARG_NAME} ALIAS omni_${ARG_NAME})
  target_include_directories(omni_${ARG_NAME} INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(omni_${ARG_NAME} INTERFACE ${ARG_LINK})
  omni_export(omni_${ARG_NAME} ${ARG_NAME})
  set(OMNI_EXPORTED_TARGETS ${OMNI_EXPORTED_TARGETS} PARENT_SCOPE)
endfunction()

# firmware: header-only, portable (C++11, no heap, no exceptions, no standard library containers).
# core takes its odometry step from it, so that the bench and the firmware integrate alike.
omni_interface_part(NAME firmware)

# core: SE(2) and omni kinematics (Eigen, and the firmware's dead reckoning).
omni_part(NAME core
  SOURCES src/core/checks.cpp src/core/random.cpp src/core/se2.cpp src/core/kinematics.cpp
          src/core/odometry.cpp
  PUBLIC Eigen3::Eigen omni::firmware)

# motion: time-optimal trajectories and their tracking; header-only under the firmware's rules, so
# that the firmware, the simulator and the bench run the same code.
omni_interface_part(NAME motion)

# plant: the simulated robot (the only part that links Box2D).
find_package(box2d 2.4 REQUIRED CONFIG)
omni_part(NAME plant
  SOURCES src/plant/box_lcp.cpp src/plant/ball.cpp src/plant/plant_world.cpp src/plant/sim_world.cpp
          src/plant/dc_motor.cpp src/plant/firmware_bridge.cpp src/plant/hall_encoder.cpp
          src/plant/omni_plant.cpp src/plant/robot_config.cpp src/plant/robot_warnings.cpp
          src/plant/sim_robot.cpp src/plant/team_tally.cpp src/plant/free_parameters.cpp src/plant/controllers.cpp
  PUBLIC omni::core omni::firmware
  PRIVATE box2d::box2d)

# link: how the bench talks to a robot. The interface is header-only (core and firmware messages);
# the in-process simulator link is a target of its own, so the bench never links the plant.
omni_interface_part(NAME link LINK omni::core omni::firmware)

omni_part(NAME sim_link
  SOURCES src/link/sim_link.cpp
  PUBLIC omni::link omni::plant)

# bench: scenarios, metrics, reports (core and the RobotLink interface only).
omni_part(NAME bench
  SOURCES src/bench/experiment.cpp src/bench/kinematics_check.cpp src/bench/metrics.cpp src/bench/path_distance.cpp
          src/bench/paper_report.cpp src/bench/run_output.cpp src/bench/runner.cpp
          src/bench/scenario.cpp src/bench/sweep.cpp src/bench/run_table.cpp src/bench/sweep_folder.cpp src/bench/team.cpp src/bench/fault_link.cpp src/bench/csv_replay.cpp
          src/bench/motion_reference.cpp src/bench/pose_estimator.cpp src/bench/odometry_budget.cpp
          src/bench/odometry_calibration.cpp src/bench/expectations.cpp
  PUBLIC omni::core omni::link
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> Threads::Threads)

# lcmtypes: the wire contract. C++ headers generated by lcm-gen at build time. Debian's LCM 1.3.1
# has only pkg-config (lcm.pc, which needs glib); LCM 1.4+ ships lcmConfig.cmake: try that first.
find_package(lcm CONFIG QUIET)
if(TARGET lcm::lcm)
  set(OMNI_LCM_LIBRARY lcm::lcm)
  set(OMNI_LCM_FROM_CONFIG TRUE)
else()
  set(OMNI_LCM_FROM_CONFIG FALSE)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
  set(OMNI_LCM_LIBRARY PkgConfig::LCM)
endif()

# NLopt (fit) and simavr (the sketch's own binary, optional) are found here too: with LCM they are
# the libraries loaded on demand (ondemand, below).
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
pkg_check_modules(SIMAVR QUIET IMPORTED_TARGET simavr)
option(OMNI_BUILD_AVR "Build the firmware-in-the-loop part (needs libsimavr-dev)" ${SIMAVR_FOUND})
if(OMNI_BUILD_AVR AND NOT SIMAVR_FOUND)
  message(FATAL_ERROR "OMNI_BUILD_AVR is on but simavr was not found (Debian: libsimavr-dev libelf-dev)")
endif()

# omni_soname(VAR NAME [HINTS dir ...]): VAR is the soname of the shared library libNAME.so (its
# DT_SONAME, what dlopen is to be given: liblcm.so.1, not the development symlink), VAR_PACKAGE the
# Debian package that installs that file (dpkg -S; else the name Debian gives it, liblcm1).
function(omni_soname VAR NAME)
  cmake_parse_arguments(ARG "" "" "HINTS" ${ARGN})
  find_library(OMNI_${NAME}_SHARED_LIBRARY NAMES ${NAME} HINTS ${ARG_HINTS} REQUIRED)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${OMNI_${NAME}_SHARED_LIBRARY}
                  OUTPUT_VARIABLE dump RESULT_VARIABLE failed)
  if(failed OR NOT dump MATCHES "SONAME +([^\n ]+)")
    message(FATAL_ERROR "${OMNI_${NAME}_SHARED_LIBRARY}: no soname found (${CMAKE_OBJDUMP} -p)")
  endif()
  set(soname ${CMAKE_MATCH_1})
  get_filename_component(dir ${OMNI_${NAME}_SHARED_LIBRARY} DIRECTORY)
  string(REGEX REPLACE "\\.so\\.([0-9]+).*$" "\\1" package "${soname}")
  string(REGEX REPLACE "\\.so\\..*$" "" stem "${soname}")
  set(package "${stem}${package}")
  execute_process(COMMAND dpkg -S ${dir}/${soname} OUTPUT_VARIABLE owner RESULT_VARIABLE failed
                  ERROR_QUIET)
  if(NOT failed AND owner MATCHES "^([^:, ]+)")
    set(package ${CMAKE_MATCH_1})
  endif()
  set(${VAR} ${soname} PARENT_SCOPE)
  set(${VAR}_PACKAGE ${package} PARENT_SCOPE)
endfunction()

# ondemand: LCM, NLopt and simavr loaded by the first call that needs them (docs/performance.md):
# their functions that omnibench calls, each forwarding to the library's own. Everything links
# this part instead of those libraries, so a plain in-process run maps and binds none of them.
omni_soname(OMNI_LCM_SONAME lcm HINTS ${LCM_LIBRARY_DIRS})
omni_soname(OMNI_NLOPT_SONAME nlopt HINTS ${NLOPT_LIBRARY_DIRS})
set(OMNI_ONDEMAND_SOURCES src/ondemand/library.cpp src/ondemand/lcm.cpp src/ondemand/nlopt.cpp)
if(OMNI_BUILD_AVR)
  omni_soname(OMNI_SIMAVR_SONAME simavr HINTS ${SIMAVR_LIBRARY_DIRS})
  list(APPEND OMNI_ONDEMAND_SOURCES src/ondemand/simavr.cpp)
endif()
omni_part(NAME ondemand
  SOURCES ${OMNI_ONDEMAND_SOURCES}
  PRIVATE ${CMAKE_DL_LIBS})
target_include_directories(omni_ondemand SYSTEM PRIVATE
  $<TARGET_PROPERTY:${OMNI_LCM_LIBRARY},INTERFACE_INCLUDE_DIRECTORIES>
  $<TARGET_PROPERTY:PkgConfig::NLOPT,INTERFACE_INCLUDE_DIRECTORIES>
  $<$<BOOL:${OMNI_BUILD_AVR}>:$<TARGET_PROPERTY:PkgConfig::SIMAVR,INTERFACE_INCLUDE_DIRECTORIES>>)
# With the Debian packages that install them, for the error when one is missing (and the Debian
# package's Depends, below: dpkg-shlibdeps sees only the libraries a program links).
target_compile_definitions(omni_ondemand PRIVATE
  OMNI_LCM_SONAME="${OMNI_LCM_SONAME}" OMNI_LCM_PACKAGE="${OMNI_LCM_SONAME_PACKAGE}"
  OMNI_NLOPT_SONAME="${OMNI_NLOPT_SONAME}" OMNI_NLOPT_PACKAGE="${OMNI_NLOPT_SONAME_PACKAGE}"
  $<$<BOOL:${OMNI_BUILD_AVR}>:OMNI_SIMAVR_SONAME="${OMNI_SIMAVR_SONAME}" OMNI_SIMAVR_PACKAGE="${OMNI_SIMAVR_SONAME_PACKAGE}">)
set(OMNI_ONDEMAND_PACKAGES "${OMNI_LCM_SONAME_PACKAGE}, ${OMNI_NLOPT_SONAME_PACKAGE}")
if(OMNI_BUILD_AVR)
  string(APPEND OMNI_ONDEMAND_PACKAGES ", ${OMNI_SIMAVR_SONAME_PACKAGE}")
endif()

find_program(OMNI_LCM_GEN lcm-gen REQUIRED)
set(OMNI_LCM_TYPES command_t telemetry_t ground_truth_t params_t step_request_t step_reply_t
                   status_t pose_t waypoints_t world_step_t world_t)
set(OMNI_LCM_SOURCES "")
set(OMNI_LCM_HEADERS "")
foreach(type IN LISTS OMNI_LCM_TYPES)
  list(APPEND OMNI_LCM_SOURCES ${PROJECT_SOURCE_DIR}/lcmtypes/omni_${type}.lcm)
  list(APPEND OMNI_LCM_HEADERS ${PROJECT_BINARY_DIR}/lcmtypes/omni/${type}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${OMNI_LCM_HEADERS}
  COMMAND ${OMNI_LCM_GEN} --cpp --cpp-hpath ${PROJECT_BINARY_DIR}/lcmtypes ${OMNI_LCM_SOURCES}
  DEPENDS ${OMNI_LCM_SOURCES}
  COMMENT "lcm-gen: C++ types from lcmtypes/*.lcm"
  VERBATIM)
add_custom_target(omni_lcmtypes_gen DEPENDS ${OMNI_LCM_HEADERS})
add_library(omni_lcmtypes INTERFACE)
add_library(omni::lcmtypes ALIAS omni_lcmtypes)
add_dependencies(omni_lcmtypes omni_lcmtypes_gen)
target_include_directories(omni_lcmtypes SYSTEM INTERFACE
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/lcmtypes> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
omni_export(omni_lcmtypes lcmtypes)
# LCM's headers; its functions from ondemand.
target_include_directories(omni_lcmtypes SYSTEM INTERFACE
  $<TARGET_PROPERTY:${OMNI_LCM_LIBRARY},INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(omni_lcmtypes INTERFACE omni::ondemand)
# lcm_coretypes.h decodes float and double by type-punning through pointers: with strict aliasing
# g++ 12 at -O2 reorders it and decodes garbage. Every target that includes the generated headers
# gets this flag; tests/link/lcm_codec_test.cpp proves the decode at the build's optimisation.
target_compile_options(omni_lcmtypes INTERFACE -fno-strict-aliasing)
# Under -fsanitize=undefined the callback trampolines of LCM 1.3.1's C++ wrapper (lcm-cpp-impl.hpp,
# compiled into every target that subscribes) fail UBSan's dynamic-type (vptr) and null checks on
# the user data LCM's C library hands back, though every message arrives intact in the release
# build. Those two checks are off for the targets that include LCM headers; all others keep them.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  target_compile_options(omni_lcmtypes INTERFACE -fno-sanitize=vptr,null)
endif()

# The Java types for lcm-spy (optional: when a JDK and Debian's lcm.jar are there).
find_package(Java COMPONENTS Development QUIET)
find_file(OMNI_LCM_JAR lcm.jar PATHS /usr/share/java /usr/local/share/java)
if(Java_FOUND AND OMNI_LCM_JAR)
  set(OMNI_LCM_JAVA_DIR ${PROJECT_BINARY_DIR}/lcmtypes-java)
  set(OMNI_LCM_TYPES_JAR ${PROJECT_BINARY_DIR}/omni_lcmtypes.jar)
  set(OMNI_LCM_JAVA_SOURCES "")
  foreach(type IN LISTS OMNI_LCM_TYPES)
    list(APPEND OMNI_LCM_JAVA_SOURCES ${OMNI_LCM_JAVA_DIR}/src/omni/${type}.java)
  endforeach()
  add_custom_command(
    OUTPUT ${OMNI_LCM_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${OMNI_LCM_JAVA_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${OMNI_LCM_JAVA_DIR}/classes
    COMMAND ${OMNI_LCM_GEN} --java --jpath ${OMNI_LCM_JAVA_DIR}/src ${OMNI_LCM_SOURCES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${OMNI_LCM_JAR} -d ${OMNI_LCM_JAVA_DIR}/classes
            ${OMNI_LCM_JAVA_SOURCES}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${OMNI_LCM_TYPES_JAR} -C ${OMNI_LCM_JAVA_DIR}/classes .
    DEPENDS ${OMNI_LCM_SOURCES}
    COMMENT "lcm-gen --java and javac: omni_lcmtypes.jar for lcm-spy"
    VERBATIM)
  add_custom_target(omni_lcmtypes_jar ALL DEPENDS ${OMNI_LCM_TYPES_JAR})
endif()

# lcm_link: codecs between domain structs and LCM messages, and the bench's link over LCM.
omni_part(NAME lcm_link
  SOURCES src/link/lcm_codec.cpp src/link/lcm_link.cpp src/link/log_replay.cpp
          src/link/robot_server.cpp
  PUBLIC omni::link omni::lcmtypes)

# serial_bridge: the real robot's serial port on the bus (what omni-bridge runs; termios lives here,
# out of what the bench and the viewer link).
omni_part(NAME serial_bridge
  SOURCES src/link/serial_bridge.cpp
  PUBLIC omni::lcm_link)

# sim_node: a simulated robot on the LCM bus (what omni-sim runs).
omni_part(NAME sim_node
  SOURCES src/link/sim_node.cpp src/link/world_node.cpp src/link/bus_wait.cpp src/link/pacer.cpp
  PUBLIC omni::lcm_link omni::sim_link)


# The sketch built for the Mega 2560 (firmware/arduino/), as the Arduino IDE builds it, with
# Debian's avr-gcc and Arduino core: the ELF the avr part runs. Built when avr-g++ is here.
# It depends on every header the sketch includes: the firmware core and the motion code it runs.
find_program(OMNI_AVR_GXX_PROGRAM avr-g++)
set(OMNI_SKETCH_ELF "")
if(OMNI_AVR_GXX_PROGRAM AND EXISTS /usr/share/arduino/hardware/arduino/avr/cores/arduino)
  set(OMNI_SKETCH_DIR ${PROJECT_BINARY_DIR}/sketch)
  set(OMNI_SKETCH_ELF ${OMNI_SKETCH_DIR}/omni_firmware.elf)
  file(GLOB OMNI_SKETCH_SOURCES CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/firmware/arduino/omni_firmware/*
       ${PROJECT_SOURCE_DIR}/include/omni/firmware/*.hpp
       ${PROJECT_SOURCE_DIR}/include/omni/motion/*.hpp)
  add_custom_command(
    OUTPUT ${OMNI_SKETCH_ELF}
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/firmware/arduino_build.sh ${PROJECT_SOURCE_DIR}
            ${OMNI_SKETCH_DIR} > ${PROJECT_BINARY_DIR}/sketch-build.log
    DEPENDS ${OMNI_SKETCH_SOURCES} ${PROJECT_SOURCE_DIR}/tests/firmware/arduino_build.sh
    COMMENT "avr-g++: the sketch for the Mega 2560 (sketch/omni_firmware.elf)"
    VERBATIM)
  add_custom_target(omni_sketch_elf ALL DEPENDS ${OMNI_SKETCH_ELF})
endif()

# paths: where the shipped robots, scenarios, tools and the sketch's ELF are. One source, two
# libraries: omni_paths_build (this build tree: the source tree and the ELF built here) is what the
# build's own apps and tests link; omni_paths, exported, takes the installed package's
# share/omnibench from the project that finds the package (cmake/omnibenchConfig.cmake.in), so that
# a user's program finds the installed files wherever the install is.
set(OMNI_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/omnibench)
omni_part(NAME paths_build SOURCES src/paths/data_paths.cpp)
target_compile_definitions(omni_paths_build PRIVATE OMNI_BUILT_DATA_DIR="${PROJECT_SOURCE_DIR}"
                                                    OMNI_BUILT_SKETCH_ELF="${OMNI_SKETCH_ELF}")
list(REMOVE_ITEM OMNI_EXPORTED_TARGETS omni_paths_build)
omni_part(NAME paths SOURCES src/paths/data_paths.cpp)
target_compile_definitions(omni_paths PRIVATE OMNI_INSTALLED_PATHS OMNI_BUILT_SKETCH_ELF="")
set(OMNI_PATHS $<BUILD_INTERFACE:omni::paths_build> $<INSTALL_INTERFACE:omni::paths>)

# config: robot files (YAML). Files are read only at the edge: apps and tests use this part.
find_package(yaml-cpp REQUIRED CONFIG)
omni_part(NAME config
  SOURCES src/config/robot_file.cpp src/config/scenario_file.cpp src/config/measurements_file.cpp src/config/robot_file_warnings.cpp
          src/config/scenario_warnings.cpp
  PUBLIC omni::plant omni::bench
  PRIVATE yaml-cpp ${OMNI_PATHS})

# avr: the sketch's own ELF on simavr's ATmega2560, joined to the plant (firmware-in-the-loop).
# Debian's libsimavr-dev (its headers; the library from ondemand); off where it is missing.
if(OMNI_BUILD_AVR)
  omni_part(NAME avr
    SOURCES src/avr/avr_board.cpp src/avr/avr_robot.cpp src/avr/avr_link.cpp
    PUBLIC omni::link omni::plant omni::sim_link
    PRIVATE omni::ondemand ${OMNI_PATHS})
  target_include_directories(omni_avr SYSTEM PRIVATE
    $<TARGET_PROPERTY:PkgConfig::SIMAVR,INTERFACE_INCLUDE_DIRECTORIES>)
endif()

# rig: how a bench reaches its robot (in process or over LCM) and records the robot that ran; the
# wiring the apps share.
omni_part(NAME rig
  SOURCES src/rig/rig.cpp src/rig/budget.cpp src/rig/calibration.cpp src/rig/team.cpp src/rig/loaded.cpp
  PUBLIC omni::bench omni::sim_link omni::lcm_link omni::config)
if(OMNI_BUILD_AVR)
  target_link_libraries(omni_rig PRIVATE omni::avr)
  target_compile_definitions(omni_rig PRIVATE OMNI_HAVE_AVR)
endif()

# fit: the simulator fitted to recorded runs (docs/fit.md), minimised by NLopt (Debian's
# libnlopt-dev; its C API, found by pkg-config as LCM is; the library from ondemand).
omni_part(NAME fit
  SOURCES src/fit/fit.cpp src/fit/sysid.cpp
  PUBLIC omni::bench omni::plant omni::rig
  PRIVATE omni::ondemand)
target_include_directories(omni_fit SYSTEM PRIVATE $<TARGET_PROPERTY:PkgConfig::NLOPT,INTERFACE_INCLUDE_DIRECTORIES>)

# view: what omni-view draws and drives, without a display: the tick source that drives any robot
# for the view (threads, pacing, pause and step), the robots it drives, its model and scenario list.
omni_part(NAME view
  SOURCES src/view/playback.cpp src/view/scenario_list.cpp src/view/tick_source.cpp
          src/view/viewed_robot.cpp
  PUBLIC omni::bench omni::sim_link omni::rig Threads::Threads
  PRIVATE omni::lcm_link omni::config)

# view_floor: the floor as omni-view draws it, on a Dear ImGui draw list, and rendered into an image
# on the CPU without a display (Debian's libimgui-dev; no GLFW, no OpenGL): omni-view and the Python
# module's render. Built where Dear ImGui is found.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IMGUI QUIET IMPORTED_TARGET GLOBAL imgui)
endif()
if(IMGUI_FOUND)
  omni_part(NAME view_floor
    SOURCES src/view/floor_draw.cpp
    PUBLIC omni::view PkgConfig::IMGUI)
  list(REMOVE_ITEM OMNI_EXPORTED_TARGETS omni_view_floor)  # not installed: Debian's imgui has no package to find
endif()

if(OMNI_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(OMNI_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(OMNI_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(OMNI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(OMNI_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The install (docs/install.md): the apps, every library with its public headers and the generated
# LCM types, an exported CMake package (find_package(omnibench CONFIG)), the shipped robots,
# scenarios, tools and sketch under share/omnibench, and the docs.
include(CMakePackageConfigHelpers)
set(OMNI_INSTALL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/omnibench)
set(OMNI_INSTALLED_APPS "")
foreach(app IN ITEMS omni-bench omni-sim omni-bridge omni-fake-firmware omni-view)
  if(TARGET ${app})
    list(APPEND OMNI_INSTALLED_APPS ${app})
  endif()
endforeach()
install(TARGETS ${OMNI_EXPORTED_TARGETS} ${OMNI_INSTALLED_APPS}
  EXPORT omnibenchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/omni DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${OMNI_LCM_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/omni)
install(EXPORT omnibenchTargets NAMESPACE omni:: DESTINATION ${OMNI_INSTALL_CMAKE_DIR})
set(OMNI_PACKAGE_HAS_AVR ${OMNI_BUILD_AVR})
if(NOT OMNI_PACKAGE_HAS_AVR)
  set(OMNI_PACKAGE_HAS_AVR FALSE)
endif()
configure_package_config_file(cmake/omnibenchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/omnibenchConfig.cmake
  INSTALL_DESTINATION ${OMNI_INSTALL_CMAKE_DIR}
  PATH_VARS OMNI_INSTALL_DATA_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/omnibenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/omnibenchConfig.cmake
              ${PROJECT_BINARY_DIR}/omnibenchConfigVersion.cmake
              cmake/omnibenchScenarioTest.cmake cmake/omnibench_data_dir.cpp
        DESTINATION ${OMNI_INSTALL_CMAKE_DIR})
install(DIRECTORY robots scenarios tools lcmtypes DESTINATION ${OMNI_INSTALL_DATA_DIR}
        PATTERN __pycache__ EXCLUDE)
if(OMNI_SKETCH_ELF)
  install(FILES ${OMNI_SKETCH_ELF} DESTINATION ${OMNI_INSTALL_DATA_DIR}/sketch)
endif()
if(OMNI_LCM_TYPES_JAR)
  install(FILES ${OMNI_LCM_TYPES_JAR} DESTINATION ${OMNI_INSTALL_DATA_DIR}/java)
endif()
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY examples DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# The Debian package: `cpack -G DEB` in the build directory writes omnibench_<version>_<arch>.deb,
# installed under /usr, its dependencies the Debian packages of the shared libraries it links
# (dpkg-shlibdeps) and of those it loads on demand (ondemand), the -dev packages a project building
# against it needs as recommendations.
set(CPACK_PACKAGE_NAME omnibench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "omnibench developers <omnibench@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, ${OMNI_ONDEMAND_PACKAGES}")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS
    "python3-matplotlib, cmake, pkg-config, libeigen3-dev, libbox2d-dev, libyaml-cpp-dev, liblcm-dev, libglib2.0-dev, libnlopt-dev, libsimavr-dev, libelf-dev")
include(CPack)
