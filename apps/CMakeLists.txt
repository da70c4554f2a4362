# cli: omni-bench's command line as a library (omni::cli), so that a user's program can be
# omni-bench with the user's own controllers (docs/own-controller.md).
omni_part(NAME cli
  SOURCES omni-bench/bench_main.cpp omni-bench/commands.cpp omni-bench/console.cpp
          omni-bench/fit_command.cpp omni-bench/budget_command.cpp omni-bench/calibrate_command.cpp
  PUBLIC omni::rig omni::fit omni::bench omni::config omni::sim_link omni::lcm_link
  PRIVATE $<BUILD_INTERFACE:CLI11::CLI11> $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_definitions(omni_cli PRIVATE OMNI_VERSION="${PROJECT_VERSION}")
set(OMNI_EXPORTED_TARGETS ${OMNI_EXPORTED_TARGETS} PARENT_SCOPE)

add_executable(omni-bench omni-bench/main.cpp)
target_link_libraries(omni-bench PRIVATE omni::cli omni::warnings)
set_target_properties(omni-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(omni-sim omni-sim/main.cpp)
target_link_libraries(omni-sim PRIVATE omni::sim_node omni::rig omni::config CLI11::CLI11 omni::warnings)
if(OMNI_BUILD_AVR)
  target_link_libraries(omni-sim PRIVATE omni::avr)
  target_compile_definitions(omni-sim PRIVATE OMNI_HAVE_AVR)
endif()
set_target_properties(omni-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(omni-bridge omni-bridge/main.cpp)
target_link_libraries(omni-bridge PRIVATE omni::serial_bridge omni::sim_link omni::config CLI11::CLI11 omni::warnings)
set_target_properties(omni-bridge PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

add_executable(omni-fake-firmware omni-fake-firmware/main.cpp)
target_link_libraries(omni-fake-firmware PRIVATE omni::plant omni::config CLI11::CLI11 omni::warnings)
if(OMNI_BUILD_AVR)
  target_link_libraries(omni-fake-firmware PRIVATE omni::avr)
  target_compile_definitions(omni-fake-firmware PRIVATE OMNI_HAVE_AVR)
endif()
set_target_properties(omni-fake-firmware PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# omni-view: optional, on when Dear ImGui (with its GLFW and OpenGL 3 backends, in Debian's
# libimgui.a), GLFW, OpenGL and stb are found. The core build and the tests never need a display.
find_package(PkgConfig QUIET)
find_package(glfw3 3.3 QUIET CONFIG)
find_package(OpenGL QUIET)
find_library(OMNI_STB_LIBRARY stb)
set(OMNI_VIEWER_DEPS_FOUND OFF)
if(IMGUI_FOUND AND glfw3_FOUND AND OPENGL_FOUND AND OMNI_STB_LIBRARY)
  set(OMNI_VIEWER_DEPS_FOUND ON)
endif()
option(OMNI_BUILD_VIEWER "Build omni-view (Dear ImGui, GLFW, OpenGL 3)" ${OMNI_VIEWER_DEPS_FOUND})
if(OMNI_BUILD_VIEWER)
  if(NOT OMNI_VIEWER_DEPS_FOUND)
    message(FATAL_ERROR "OMNI_BUILD_VIEWER is on but libimgui-dev, libglfw3-dev, libgl-dev or "
                        "libstb-dev is missing: bash scripts/setup.sh installs them")
  endif()
  add_executable(omni-view omni-view/main.cpp omni-view/draw.cpp)
  # The backends' headers sit in backends/ beside imgui.h.
  find_path(OMNI_IMGUI_BACKENDS imgui_impl_glfw.h PATH_SUFFIXES imgui/backends REQUIRED)
  target_include_directories(omni-view SYSTEM PRIVATE ${OMNI_IMGUI_BACKENDS})
  target_link_libraries(omni-view PRIVATE omni::view omni::view_floor omni::bench omni::config omni::rig omni::sim_link omni::lcm_link
                                          PkgConfig::IMGUI glfw OpenGL::GL ${OMNI_STB_LIBRARY}
                                          CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
                                          omni::warnings)
  set_target_properties(omni-view PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()
