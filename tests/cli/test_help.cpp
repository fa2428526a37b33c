// `train --help` through the real binary: every key of every preset, with its default, one line
// on what it means and where the default comes from.
#include <doctest/doctest.h>

#include <regex>

#include "binary.hpp"
#include "rl/experiments/presets.hpp"

using orthorl::testing::run_binary;

TEST_CASE("train --help lists every key with its default, a description and its source") {
  const auto r = run_binary({"train", "--help"});
  REQUIRE(r.status == 0);
  const orthorl::rl::Preset& p = orthorl::rl::find_preset("cartpole-dqn");
  for (auto it = p.config.begin(); it != p.config.end(); ++it) {
    CAPTURE(it.key());
    // "  key = default   description [source]" on one line.
    std::string value = it.value().dump();
    value = std::regex_replace(value, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)");
    CHECK(std::regex_search(r.out, std::regex("\n  " + it.key() + " = " + value +
                                              " +[^ \n][^\n]{4,} \\[(paper|purejaxrl|ours)\\]\n")));
  }
  CHECK(r.out.find("preset acrobot-dqn differs in: env = \"Acrobot-v1\"") != std::string::npos);
  // A preset equal to its agent's first says so instead of listing nothing.
  CHECK(r.out.find("preset breakout-ppo has the same values (a name for sweeps)") !=
        std::string::npos);
  CHECK(r.out.find("differs in: \n") == std::string::npos);
  CHECK(r.out.find("--strict") != std::string::npos);
}
