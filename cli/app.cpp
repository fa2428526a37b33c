// orthorl: the command, one subcommand per file in cli/.
// Exit status: 0 done, 1 failed (a run that failed, any unexpected error), 2 bad input (a flag,
// a config value, a file the user wrote or pointed at), 3 stopped by a signal after a checkpoint.
#include "cli/app.hpp"

#include <cstdio>
#include <exception>

#include "cli/commands.hpp"
#include "rl/core/build_info.hpp"
#include "tensor/error.hpp"

namespace orthorl::cli {

int run(int argc, char** argv) {
  CLI::App app{"orthorl: deep RL with low-dimensional orthogonal bottlenecks"};
  app.footer("Exit status: 0 done, 1 failed, 2 bad input, 3 stopped by a signal (resumable).");
  app.set_version_flag("--version", [] { return orthorl::rl::version_text(); },
                       "Print the version, git commit, GEMM backend, compiler and build type");
  app.require_subcommand(1);
  add_env_command(app);
  add_theory_command(app);
  add_train_command(app);
  add_sweep_command(app);
  add_report_command(app);
  add_demo_command(app);
  add_eval_command(app);
  add_manifold_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    std::printf("%s", e.what());
    return 0;
  } catch (const CLI::RuntimeError& e) {  // (a ParseError subclass: caught first)
    // A subcommand that already reported its outcome and chose the exit status.
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    // CLI11's own messages name the bad option; every parse error is bad input.
    std::fprintf(stderr, "orthorl: %s\n", e.what());
    return orthorl::kExitBadInput;
  } catch (const orthorl::InputError& e) {
    std::fprintf(stderr, "orthorl: %s\n", e.what());
    return orthorl::kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "orthorl: error: %s\n", e.what());
    return orthorl::kExitFailed;
  }
  return 0;
}

}  // namespace orthorl::cli
