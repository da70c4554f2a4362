#pragma once
// omni-bench's command line as a function: the omni-bench program is main() calling it, and a
// user's own program is the same command line with the user's own controllers registered first
// (omni/plant/controllers.hpp; docs/own-controller.md).

namespace omni::apps {

/// Parses argv as omni-bench does and runs the subcommand; returns the exit status (0 done, 1 the
/// run failed or a band was missed, 2 bad input).
int bench_main(int argc, char** argv);

}  // namespace omni::apps
