// The orthorl command's subcommands: each file cmd_<name>.cpp adds one subcommand to the app.
// cli/ only parses and dispatches; the work lives in the modules.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "tensor/error.hpp"

namespace orthorl::cli {

void add_env_command(CLI::App& app);       // cmd_env.cpp
void add_theory_command(CLI::App& app);    // cmd_theory.cpp
void add_train_command(CLI::App& app);     // cmd_train.cpp
void add_sweep_command(CLI::App& app);     // cmd_sweep.cpp
void add_report_command(CLI::App& app);    // cmd_report.cpp
void add_demo_command(CLI::App& app);      // cmd_demo.cpp
void add_eval_command(CLI::App& app);      // cmd_eval.cpp
void add_manifold_command(CLI::App& app);  // cmd_manifold.cpp
// The report of a sweep directory, as `orthorl report` makes it (table and k_min printed, files
// written, plots unless plots = false); the demo ends with it.
void report_sweep(const std::string& sweep, int resamples, bool plots);  // cmd_report.cpp

// The items of a comma list, empty ones dropped: --preset, --k, --projection, --variants.
std::vector<std::string> split_commas(const std::string& list);  // cmd_sweep.cpp

// python3 tools/<script_name> DIR from this source tree (plots.cpp): no python3 or matplotlib
// is a warning on stderr naming `command`, never a failure of the command.
void run_plot_script(const std::string& command, const std::string& script_name,
                     const std::string& dir);

}  // namespace orthorl::cli
