// orthorl: one binary, one subcommand per file in cli/.
#include <cstdio>
#include <exception>

#include "cli/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"orthorl: deep RL with low-dimensional orthogonal bottlenecks"};
  app.require_subcommand(1);
  orthorl::cli::add_env_command(app);
  orthorl::cli::add_theory_command(app);
  orthorl::cli::add_train_command(app);
  orthorl::cli::add_sweep_command(app);
  orthorl::cli::add_report_command(app);
  orthorl::cli::add_demo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::RuntimeError& e) {  // (a ParseError subclass: caught first)
    // A subcommand that already reported its outcome and chose the exit status.
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    // CLI11's own messages name the bad option; every parse error is bad input: status 2.
    std::fprintf(stderr, "orthorl: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    // Bad values found while running (unknown env, k > D, malformed file): one sentence, 2.
    std::fprintf(stderr, "orthorl: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orthorl: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
