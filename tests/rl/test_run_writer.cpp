#include <doctest/doctest.h>

#include <filesystem>

#include "rl/core/run_lock.hpp"
#include "rl/core/run_writer.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {
std::string tmpdir(const std::string& name) {
  const std::string p = orthorl::testing::scratch_path("run_writer_" + name);
  std::filesystem::create_directories(p);
  return p;
}

MetricsRow row(double steps, double ret) {
  MetricsRow r;
  r.set("env_steps", steps);
  r.set("eval_return_mean", ret);
  return r;
}
}  // namespace

TEST_CASE("metrics.csv takes its header from the named fields of the first row") {
  const std::string dir = tmpdir("header");
  RunWriter w(dir);
  w.add_evaluation(row(10, 1.5), 10, {1.0, 2.0});
  w.add_evaluation(row(20, 0.1), 20, {3.0});
  CHECK(read_file(dir + "/metrics.csv") == "env_steps,eval_return_mean\n10,1.5\n20,0.10000000000000001\n");
  CHECK(read_file(dir + "/eval_episodes.csv") == "env_steps,episode,return\n10,0,1\n10,1,2\n20,0,3\n");
  MetricsRow other;
  other.set("eval_return_mean", 1);
  other.set("env_steps", 30);
  CHECK_THROWS_WITH_AS(w.add_evaluation(other, 30, {}), doctest::Contains("columns differ"),
                       std::invalid_argument);
  CHECK(row(1, 2).at("eval_return_mean") == 2);
  CHECK_THROWS_WITH_AS(row(1, 2).at("td_loss"), doctest::Contains("'td_loss'"),
                       std::invalid_argument);
}

TEST_CASE("the writer's archive restores the rows and rewrites both files") {
  const std::string dir = tmpdir("archive");
  RunWriter w(dir);
  w.add_evaluation(row(10, std::nan("")), 10, {1.0});
  w.add_evaluation(row(20, 4.25), 20, {2.0});
  Archive out = Archive::writer();
  out("writer", w);
  const std::string metrics = read_file(dir + "/metrics.csv");
  std::filesystem::remove(dir + "/metrics.csv");
  RunWriter back(dir);
  Archive in = Archive::reader(out.bytes(), "test");
  in("writer", back);
  CHECK(back.columns() == w.columns());
  CHECK(back.rows().size() == 2);
  CHECK(std::isnan(back.rows()[0][1]));
  CHECK(read_file(dir + "/metrics.csv") == metrics);
}

TEST_CASE("a run directory's lock admits one holder, and a sweep can see it is held") {
  const std::string dir = tmpdir("lock");
  CHECK(!RunLock::held_elsewhere(dir));
  {
    RunLock held(dir);
    CHECK(RunLock::held_elsewhere(dir));
    CHECK_THROWS_WITH_AS(RunLock{dir}, doctest::Contains("being trained by another process"),
                         InputError);
  }
  CHECK(!RunLock::held_elsewhere(dir));
  CHECK_NOTHROW(RunLock{dir});
}
