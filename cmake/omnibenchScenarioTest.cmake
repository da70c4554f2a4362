# omnibench_add_scenario_test(NAME SCENARIO [ROBOT FILE] [SEED N] [LINK sim|lcm|avr]
#                             [COMMAND TARGET|PATH] [JUNIT FILE] [ARGS ...])
#
# Registers a ctest NAME that runs `omni-bench run SCENARIO --check`: it fails when a metric falls
# outside the scenario's expect: bands (exit 1) or the input is bad (exit 2). SCENARIO and ROBOT are
# a file, relative to the calling CMakeLists.txt's directory, or a shipped name (the installed
# file). COMMAND is the program to run in place of the installed omni-bench: a user's own
# (omni::cli with the user's controllers registered, docs/own-controller.md), as a target defined
# before the call or an absolute path. JUNIT writes the bands
# as a JUnit XML report (relative to the build directory). The run's files go to
# <build dir>/omnibench-runs/NAME. ARGS are passed after the others.
function(omnibench_add_scenario_test)
  cmake_parse_arguments(ARG "" "NAME;SCENARIO;ROBOT;SEED;LINK;COMMAND;JUNIT" "ARGS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "omnibench_add_scenario_test: unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(ARG_KEYWORDS_MISSING_VALUES)
    message(FATAL_ERROR "omnibench_add_scenario_test: ${ARG_KEYWORDS_MISSING_VALUES} given without a value")
  endif()
  if(NOT ARG_NAME OR NOT ARG_SCENARIO)
    message(FATAL_ERROR "omnibench_add_scenario_test: NAME and SCENARIO are required")
  endif()
  if(ARG_LINK AND NOT ARG_LINK MATCHES "^(sim|lcm|avr)$")
    message(FATAL_ERROR "omnibench_add_scenario_test(${ARG_NAME}): LINK must be sim, lcm or avr, "
                        "not '${ARG_LINK}'")
  endif()
  if(DEFINED ARG_SEED AND NOT ARG_SEED MATCHES "^[0-9]+$")
    message(FATAL_ERROR "omnibench_add_scenario_test(${ARG_NAME}): SEED must be a whole number "
                        "from 0, not '${ARG_SEED}'")
  endif()
  # A file beside the calling CMakeLists.txt, or a shipped name (the installed one's file).
  set(shipped_SCENARIO scenarios)
  set(shipped_ROBOT robots)
  foreach(kind IN ITEMS SCENARIO ROBOT)
    if(NOT DEFINED ARG_${kind})
      continue()
    endif()
    if(ARG_${kind} MATCHES "/" OR ARG_${kind} MATCHES "\\.yaml$")
      get_filename_component(ARG_${kind} "${ARG_${kind}}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
      if(NOT EXISTS "${ARG_${kind}}")
        message(FATAL_ERROR "omnibench_add_scenario_test(${ARG_NAME}): ${kind} ${ARG_${kind}}: no such file")
      endif()
    else()
      set(file "${OMNIBENCH_DATA_DIR}/${shipped_${kind}}/${ARG_${kind}}.yaml")
      if(NOT EXISTS "${file}")
        file(GLOB known RELATIVE "${OMNIBENCH_DATA_DIR}/${shipped_${kind}}" "${OMNIBENCH_DATA_DIR}/${shipped_${kind}}/*.yaml")
        string(REPLACE ".yaml" "" known "${known}")
        string(REPLACE ";" ", " known "${known}")
        message(FATAL_ERROR "omnibench_add_scenario_test(${ARG_NAME}): ${kind} ${ARG_${kind}}: not a "
                            "file and not a shipped one (shipped: ${known})")
      endif()
      set(ARG_${kind} "${file}")
    endif()
  endforeach()
  if(NOT ARG_COMMAND)
    set(ARG_COMMAND omni::omni-bench)
  endif()
  if(TARGET ${ARG_COMMAND})
    set(program $<TARGET_FILE:${ARG_COMMAND}>)
  elseif(IS_ABSOLUTE "${ARG_COMMAND}" AND EXISTS "${ARG_COMMAND}" AND NOT IS_DIRECTORY "${ARG_COMMAND}")
    set(program ${ARG_COMMAND})
  else()
    message(FATAL_ERROR "omnibench_add_scenario_test(${ARG_NAME}): COMMAND ${ARG_COMMAND}: not a "
                        "target defined before this call, nor an absolute path to a program")
  endif()
  set(command ${program} run ${ARG_SCENARIO} --check --force
              --out ${CMAKE_CURRENT_BINARY_DIR}/omnibench-runs/${ARG_NAME})
  if(ARG_ROBOT)
    list(APPEND command --robot-config ${ARG_ROBOT})
  endif()
  if(DEFINED ARG_SEED)
    list(APPEND command --seed ${ARG_SEED})
  endif()
  if(ARG_LINK)
    list(APPEND command --link ${ARG_LINK})
  endif()
  if(ARG_JUNIT)
    get_filename_component(junit "${ARG_JUNIT}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_BINARY_DIR}")
    list(APPEND command --junit ${junit})
  endif()
  add_test(NAME ${ARG_NAME} COMMAND ${command} ${ARG_ARGS})
endfunction()
