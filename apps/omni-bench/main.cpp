// omni-bench: the test bench for three-omni-wheel robots (bench_main.cpp).

#include "omni/cli/bench_main.hpp"

int main(int argc, char** argv) { return omni::apps::bench_main(argc, argv); }
