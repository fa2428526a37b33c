// `orthorl --version` through the real binary: the version and the build facts a bug report
// needs, the commit being the one the binary was built from.
#include <doctest/doctest.h>

#include <cstdio>
#include <regex>

#include "binary.hpp"
#include "tensor/gemm.hpp"

using orthorl::testing::run_binary;

namespace {

// Runs `git -C <source tree> args`; its first line of output, or empty when git fails.
std::string git(const std::string& args) {
  const std::string cmd =
      "git -C '" + std::string(ORTHORL_TEST_DATA) + "/../..' " + args + " 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return "";
  char buf[64] = {0};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  const int status = ::pclose(p);
  std::string s = got ? buf : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return status == 0 ? (s.empty() ? "ok" : s) : "";
}

}  // namespace

TEST_CASE("--version prints the version, commit, GEMM backend, compiler and build type") {
  const auto r = run_binary({"--version"});
  CHECK(r.status == 0);
  CHECK(r.err.empty());
  CHECK(std::regex_search(r.out, std::regex("^orthorl [0-9]+\\.[0-9]+\\.[0-9]+\n")));
  std::smatch m;
  const std::regex commit_line("\ngit commit: ([0-9a-f]{12}(-dirty)?|unknown)\n");
  REQUIRE(std::regex_search(r.out, m, commit_line));
  // In a git checkout: a commit of this history (HEAD, or an ancestor when commits were made
  // since the last build).
  if (!git("rev-parse HEAD").empty()) {
    const std::string commit = m[1].str().substr(0, 12);
    CHECK(git("merge-base --is-ancestor " + commit + " HEAD") == "ok");
  }
  CHECK(r.out.find("\nGEMM: " + std::string(orthorl::gemm_backend()) + "\n") != std::string::npos);
  CHECK(std::regex_search(r.out, std::regex("\ncompiler: [A-Za-z]+ [0-9.]+\n")));
  CHECK(std::regex_search(r.out, std::regex("\nbuild type: \\w+\n")));
}
