# A project of one's own against the installed omnibench: a wheel controller of one's own in the
# simulator, and one's own scenarios gating one's own CI. Build it against an install:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<omnibench's install prefix>
#   cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.25)
project(own_controller LANGUAGES CXX)

find_package(omnibench 0.1 CONFIG REQUIRED)

add_executable(my-bench main.cpp)
target_link_libraries(my-bench PRIVATE omni::cli)

enable_testing()
# Each runs `my-bench run SCENARIO --check` with the robot that names the controller, and writes
# the bands as a JUnit report beside the build.
omnibench_add_scenario_test(NAME table1-pi-ff SCENARIO scenarios/table1-step.yaml
                            ROBOT robots/pi-ff.yaml COMMAND my-bench JUNIT junit/table1-pi-ff.xml)
omnibench_add_scenario_test(NAME fig9-pi-ff SCENARIO scenarios/fig9-drift.yaml
                            ROBOT robots/pi-ff.yaml COMMAND my-bench SEED 1 JUNIT junit/fig9-pi-ff.xml)
# The installed omni-bench gates the same drift with the paper's own PI, and a sweep of 8 seeds
# on the statistic's band.
omnibench_add_scenario_test(NAME fig9-pi SCENARIO scenarios/fig9-drift.yaml SEED 1)
omnibench_add_scenario_test(NAME fig9-pi-sweep SCENARIO scenarios/fig9-drift.yaml RUNS 8
                            JUNIT junit/fig9-pi-sweep.xml)
