// The orthorl command as a function, so that a program which registers its own agent
// (rl/experiments/presets.hpp: register_agent) offers the same subcommands, train, sweep and
// report among them, with the same options and exit statuses (examples/05_reinforce.cpp).
#pragma once

namespace orthorl::cli {

// Parses argv, runs the subcommand and returns the exit status: 0 done, 1 failed, 2 bad input,
// 3 stopped by a signal after a checkpoint.
int run(int argc, char** argv);

}  // namespace orthorl::cli
