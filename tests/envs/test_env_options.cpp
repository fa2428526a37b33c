// EnvOptions (envs/env_options.hpp): generic key=value pairs, ordered, later keys overriding
// earlier ones, keys checked by each env family.
#include <doctest/doctest.h>

#include <string>
#include <string_view>
#include <vector>

#include "envs/env_options.hpp"
#include "tensor/error.hpp"

using orthorl::InputError;
using orthorl::envs::EnvOptions;

TEST_CASE("env options parse from key=value strings in order, a later value overriding") {
  const std::vector<std::string> kv = {"b=1", "a=x=y", "b=2", "c="};
  const EnvOptions o = EnvOptions::parse(kv);
  REQUIRE(o.entries.size() == 3);
  CHECK(o.entries[0] == std::pair<std::string, std::string>{"b", "2"});
  CHECK(o.entries[1] == std::pair<std::string, std::string>{"a", "x=y"});
  CHECK(o.entries[2] == std::pair<std::string, std::string>{"c", ""});
  CHECK(*o.find("a") == "x=y");
  CHECK(o.find("d") == nullptr);
  CHECK(EnvOptions{}.empty());
  EnvOptions s;
  s.set("k", "1");
  s.set("k", "2");
  CHECK(s.entries.size() == 1);
  CHECK(*s.find("k") == "2");
}

TEST_CASE("an env option that is not key=value is refused as bad input") {
  for (const char* bad : {"sticky", "=0.1", ""})
    CHECK_THROWS_AS(EnvOptions::parse(std::vector<std::string>{bad}), InputError);
  CHECK_THROWS_WITH_AS(EnvOptions::parse(std::vector<std::string>{"sticky"}),
                       "env option 'sticky' is not key=value (such as actions=full)", InputError);
}

TEST_CASE("check_keys names the first key outside the accepted ones and lists those") {
  const EnvOptions o = EnvOptions::parse(std::vector<std::string>{"a=1", "z=2"});
  constexpr std::string_view ab[] = {"a", "b"};
  CHECK_THROWS_WITH_AS(o.check_keys("Game", ab), "unknown env option 'z' for Game; accepted: a, b",
                       InputError);
  CHECK_THROWS_WITH_AS(o.check_keys("CartPole-v1", {}),
                       "unknown env option 'a' for CartPole-v1, which takes none", InputError);
  constexpr std::string_view az[] = {"z", "a"};
  CHECK_NOTHROW(o.check_keys("Game", az));
  CHECK_NOTHROW(EnvOptions{}.check_keys("CartPole-v1", {}));
}
