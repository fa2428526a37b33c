// `orthorl sweep --emit-slurm`: the array script and its task list, run through the binary, and
// the script itself run with bash as a Slurm array task would run it (SLURM_ARRAY_TASK_ID set).
// The same script on a real Slurm: tests/cluster/slurm_array.sh.
#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tensor/atomic_file.hpp"
#include "tests/cli/binary.hpp"

namespace fs = std::filesystem;
using orthorl::read_file;
using orthorl::testing::run_binary;
using orthorl::testing::run_program;
using orthorl::testing::scratch_path;

namespace {

const std::vector<std::string> kGrid = {"sweep", "--preset", "cartpole-dqn", "--k", "none,2",
                                        "--seeds", "2", "--steps", "2000", "--set", "num_evals=2",
                                        "--set", "test_envs=4", "--quiet"};

// The grid's sweep emitted into `out` from the directory cwd.
orthorl::testing::Output emit(const std::string& out, const std::string& cwd = "") {
  std::vector<std::string> args = {ORTHORL_BINARY};
  args.insert(args.end(), kGrid.begin(), kGrid.end());
  args.insert(args.end(), {"--out", out, "--emit-slurm"});
  return run_program("env", args, cwd);
}

// bash SCRIPT as array task `task` ("" for none).
orthorl::testing::Output run_task(const std::string& script, const std::string& task) {
  if (task.empty()) return run_program("env", {"-u", "SLURM_ARRAY_TASK_ID", "bash", script});
  return run_program("env", {"SLURM_ARRAY_TASK_ID=" + task, "bash", script});
}

}  // namespace

TEST_CASE("an emitted array names every path absolutely, whatever the directory it was made in") {
  const std::string root = scratch_path("emit_relative");
  fs::create_directories(root);
  const auto o = emit("grid", root);
  REQUIRE(o.status == 0);
  const std::string abs = fs::canonical(root).string() + "/grid";
  const std::string script = read_file(abs + "/sweep.sbatch");
  CHECK(script.find("#SBATCH --output=\"" + abs + "/slurm-%A_%a.out\"") != std::string::npos);
  CHECK(script.find("tasks='" + abs + "/tasks.txt'") != std::string::npos);
  const auto tasks = orthorl::testing::lines(read_file(abs + "/tasks.txt"));
  REQUIRE(tasks.size() == 4);
  // Seed-major, as a local sweep runs them.
  CHECK(tasks[0].find("'--out' '" + abs + "/CartPole-v1/none/seed0'") != std::string::npos);
  CHECK(tasks[1].find("'--out' '" + abs + "/CartPole-v1/fixed-k2/seed0'") != std::string::npos);
  CHECK(tasks[2].find("'--out' '" + abs + "/CartPole-v1/none/seed1'") != std::string::npos);
  CHECK(tasks[3].find("'--out' '" + abs + "/CartPole-v1/fixed-k2/seed1'") != std::string::npos);
}

TEST_CASE("an emitted array asks to be requeueable and keeps a requeued task's log") {
  const std::string out = scratch_path("emit_requeue");
  REQUIRE(emit(out).status == 0);
  const std::string script = read_file(out + "/sweep.sbatch");
  CHECK(script.find("#SBATCH --array=0-3\n") != std::string::npos);
  CHECK(script.find("#SBATCH --signal=B:USR1@120\n") != std::string::npos);
  CHECK(script.find("#SBATCH --requeue\n") != std::string::npos);
  CHECK(script.find("#SBATCH --open-mode=append\n") != std::string::npos);
}

TEST_CASE("an array task runs its line, then exits at once once its run has finished") {
  // A space and a % in the path: a % in --output is a Slurm pattern unless doubled.
  const std::string out = scratch_path("emit_task 100%");
  REQUIRE(emit(out).status == 0);
  const std::string script = out + "/sweep.sbatch";
  CHECK(read_file(script).find("#SBATCH --output=\"" + out.substr(0, out.size() - 1) +
                               "%%/slurm-%A_%a.out\"") != std::string::npos);
  const std::string run = out + "/CartPole-v1/fixed-k2/seed1";
  const auto first = run_task(script, "3");
  CHECK_MESSAGE(first.status == 0, first.err);
  REQUIRE(fs::exists(run + "/summary.json"));
  const std::string metrics = read_file(run + "/metrics.csv");
  // Again: nothing is trained and nothing rewritten.
  const auto again = run_task(script, "3");
  CHECK(again.status == 0);
  CHECK(again.err.empty());
  CHECK(read_file(run + "/metrics.csv") == metrics);
  CHECK_FALSE(fs::exists(out + "/CartPole-v1/none/seed0"));
}

TEST_CASE("the array script outside an array, or as a task past its end, stops with status 2") {
  const std::string out = scratch_path("emit_bad_task");
  REQUIRE(emit(out).status == 0);
  const std::string script = out + "/sweep.sbatch";
  const auto outside = run_task(script, "");
  CHECK(outside.status == 2);
  CHECK(outside.err.find("not a Slurm array task (submit it with: sbatch '" + script + "')") !=
        std::string::npos);
  const auto past = run_task(script, "4");
  CHECK(past.status == 2);
  CHECK(past.err.find("array task 4 has no line in " + out + "/tasks.txt; accepted: 0 to 3 (4 "
                      "runs)") != std::string::npos);
  CHECK_FALSE(fs::exists(out + "/CartPole-v1"));
}

TEST_CASE("--emit-slurm refuses a sweep directory with a quote in its path") {
  const std::string out = scratch_path("emit_it's");
  const auto o = emit(out);
  CHECK(o.status == 2);
  CHECK(o.err.find("holds a quote or a newline; accepted: a path without ', \" or newlines") !=
        std::string::npos);
  CHECK_FALSE(fs::exists(out + "/sweep.sbatch"));
}
