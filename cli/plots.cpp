#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "cli/commands.hpp"

extern char** environ;

namespace orthorl::cli {

void run_plot_script(const std::string& command, const std::string& script_name,
                     const std::string& dir) {
  const std::string script = std::string(ORTHORL_SOURCE_DIR) + "/tools/" + script_name;
  const std::string who = "orthorl " + command + ": warning: ";
  if (!std::filesystem::exists(script)) {
    std::fprintf(stderr, "%s%s not found; no plots\n", who.c_str(), script.c_str());
    return;
  }
  std::fflush(stdout);  // what the command printed comes before what the script prints
  std::vector<std::string> args = {"python3", script, dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, "python3", nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    std::fprintf(stderr, "%scannot run python3 (%s); no plots (install python3 and "
                 "python3-matplotlib)\n", who.c_str(), std::strerror(rc));
    return;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    std::fprintf(stderr, "%s%s failed (status %d); no plots (it needs python3-matplotlib)\n",
                 who.c_str(), script.c_str(), WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

}  // namespace orthorl::cli
