// The teaching examples (examples/), run as a reader runs them: each must exit 0, print every
// claim it is known to make, and each printed claim must hold when re-read from the printed
// numbers. The output that docs/tutorial.md quotes must be what the programs print now.
#include <doctest/doctest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "../cli/binary.hpp"
#include "../rl/run_compare.hpp"
#include "tensor/atomic_file.hpp"

namespace fs = std::filesystem;

namespace testing = orthorl::testing;

namespace {

std::string tmpdir(const std::string& name) { return testing::scratch_path("example_" + name); }

struct Output {
  std::string text;  // stdout
  int status = -1;   // exit status
};

// Runs `binary args` (args split at spaces) to its end: its stdout (then its stderr, with
// stderr_too) and its exit status.
Output run(const std::string& binary, const std::string& args = "", bool stderr_too = false) {
  std::vector<std::string> argv;
  std::istringstream words(args);
  for (std::string w; words >> w;) argv.push_back(w);
  const testing::Output o = testing::run_program(binary, argv);
  return {stderr_too ? o.out + o.err : o.out, o.status};
}

std::string example(const std::string& name) {
  return std::string(ORTHORL_EXAMPLES_DIR) + "/" + name;
}

// Every "claim <name>: <value> <= <bound>  holds|FAILS" line: its name, after re-checking the
// relation on the printed numbers and the printed verdict against it.
std::vector<std::string> checked_claims(const std::string& text) {
  static const std::regex line(R"(claim (.+): (\S+) (<=|>=) (\S+)  (holds|FAILS))");
  std::vector<std::string> names;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_match(l, m, line)) continue;
    const double value = std::stod(m[2]), bound = std::stod(m[4]);
    const bool holds = m[3] == "<=" ? value <= bound : value >= bound;
    INFO(l);
    CHECK(holds);
    CHECK(m[5] == "holds");
    names.push_back(m[1]);
  }
  return names;
}

// Runs an example and checks that it makes exactly these claims and that every one holds.
void check_example(const std::string& name, const std::vector<std::string>& claims) {
  const Output out = run(example(name));
  INFO(out.text);
  CHECK(out.status == 0);
  CHECK(checked_claims(out.text) == claims);
}

// The blocks docs/tutorial.md quotes after "<!-- <kind> of NAME -->", each in a fenced block:
// kind "output" (a program's output, ```text) or "source" (a file's text, ```cpp).
std::vector<std::pair<std::string, std::string>> tutorial_quotes(const std::string& kind) {
  const std::string doc = orthorl::read_file(ORTHORL_TUTORIAL);
  const std::regex quote("<!-- " + kind + R"( of (\S+) -->\n```\w+\n([^`]*)```)");
  std::vector<std::pair<std::string, std::string>> out;
  for (std::sregex_iterator it(doc.begin(), doc.end(), quote), end; it != end; ++it)
    out.emplace_back((*it)[1], (*it)[2]);
  return out;
}

// The figures of a printed line, and the line with each replaced by '#'.
std::pair<std::string, std::vector<double>> split_figures(const std::string& line) {
  static const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::pair<std::string, std::vector<double>> out;
  std::string::const_iterator from = line.begin();
  for (std::sregex_iterator it(line.begin(), line.end(), number), end; it != end; ++it) {
    out.first.append(from, (*it)[0].first).push_back('#');
    out.second.push_back(std::stod((*it)[0].str()));
    from = (*it)[0].second;
  }
  out.first.append(from, line.end());
  return out;
}

// Whether a quoted line is what a program printed, up to the CPU: the same words and layout, and
// figures that agree to 2% or are both round-off (at most 1e-12). The vector width of
// -march=native (AVX2 or AVX-512) changes the order of sums, so round-off figures and the last
// digits of a float32 training loss differ from one CPU to another.
bool same_line(const std::string& quoted, const std::string& printed) {
  const auto [q_text, q] = split_figures(quoted);
  const auto [p_text, p] = split_figures(printed);
  if (q_text != p_text || q.size() != p.size()) return false;
  for (size_t i = 0; i < q.size(); ++i) {
    const double a = std::abs(q[i]), b = std::abs(p[i]);
    const bool round_off = a <= 1e-12 && b <= 1e-12;
    if (!round_off && std::abs(q[i] - p[i]) > 0.02 * std::max(a, b)) return false;
  }
  return true;
}

// Whether the quoted block is a run of consecutive lines of the output (same_line).
bool quoted_in(const std::string& quote, const std::string& output) {
  const std::vector<std::string> q = testing::lines(quote), o = testing::lines(output);
  for (size_t start = 0; start + q.size() <= o.size(); ++start) {
    size_t i = 0;
    while (i < q.size() && same_line(q[i], o[start + i])) ++i;
    if (i == q.size()) return true;
  }
  return false;
}

}  // namespace

// The learning check of REINFORCE: env steps per seed, and the median final return it needs.
constexpr int kLearnSteps = 50000;
constexpr double kLearnedReturn = 100;

TEST_CASE("example 01_tape: every gradient matches its closed form and gradcheck") {
  check_example("01_tape", {"dW = x^T dpre", "db = sum_rows dpre", "dx = dpre W^T",
                            "gradcheck max error", "gradcheck max |grad|"});
}

TEST_CASE("example 02_bottleneck: dW = (dL/dA) B^T, and B takes a gradient only when trainable") {
  check_example("02_bottleneck",
                {"dz = dh B^T", "dW = phi^T dz", "dW = (dL/dA) B^T",
                 "dW has rank k: singular value k+1", "B receives nothing in mode fixed: |dB|",
                 "dB = z^T dh", "dW is the same in both modes", "a trained B leaves B^T B = I"});
}

TEST_CASE("example 02_bottleneck --dot writes the tape as Graphviz dot") {
  const std::string path = tmpdir("tape.dot");
  REQUIRE(run(example("02_bottleneck"), "--dot " + path).status == 0);
  const std::string dot = orthorl::read_file(path);
  CHECK(dot.rfind("digraph tape {", 0) == 0);
  CHECK(dot.find("matmul") != std::string::npos);
}

TEST_CASE("docs/tutorial_tape.png shows the tape example 02 builds now") {
  // The picture's source, committed beside it by tools/render_tape.sh, is the tape of today.
  const std::string docs = std::string(ORTHORL_SOURCE_DIR) + "/docs/";
  const std::string fresh = tmpdir("tape_now.dot");
  REQUIRE(run(example("02_bottleneck"), "--dot " + fresh).status == 0);
  INFO("rerun tools/render_tape.sh: docs/tutorial_tape.dot no longer is the tape of example 02");
  CHECK(orthorl::read_file(fresh) == orthorl::read_file(docs + "tutorial_tape.dot"));
  // The picture is that source rendered, where Graphviz is installed to render it again.
  if (testing::run_program("/bin/sh", {"-c", "command -v dot"}).status != 0) {
    MESSAGE(
        "SKIPPED: the PNG check of docs/tutorial_tape.png needs Graphviz's dot "
        "(apt-get install graphviz); the .dot check above ran");
    return;
  }
  const std::string png = tmpdir("tape_now.png");
  REQUIRE(testing::run_program("dot", {"-Tpng", "-Gdpi=80", docs + "tutorial_tape.dot", "-o", png})
              .status == 0);
  INFO("rerun tools/render_tape.sh: docs/tutorial_tape.png is not its .dot rendered");
  CHECK(orthorl::read_file(png) == orthorl::read_file(docs + "tutorial_tape.png"));
}

TEST_CASE("example 03_trainability: A_t = C_t behind an orthonormal B, not behind a Gaussian B") {
  check_example("03_trainability",
                {"orthonormal B: max_t |A_t - C_t|", "orthonormal B: max_t |theta_t - theta'_t|",
                 "orthonormal B: the loss fell to a tenth", "Gaussian B: |A_T - C_T|",
                 "Gaussian B: the gap grows, |A_20 - C_20| / |A_1 - C_1|",
                 "Gaussian B: each step is the B^T B-preconditioned step",
                 "orthonormal B: the same identity with B^T B = I"});
}

TEST_CASE("example 04_custom_op: softplus written outside the library passes gradcheck") {
  check_example("04_custom_op",
                {"softplus = log(1 + e^x)", "softplus gradcheck max error",
                 "softplus gradcheck max |grad|", "the network learned: final loss / first loss"});
}

TEST_CASE("example 05_reinforce: sweep trains REINFORCE to learn CartPole, report reads it") {
  const std::string dir = tmpdir("reinforce_sweep"), exe = example("05_reinforce");
  REQUIRE(run(exe, "sweep --preset cartpole-reinforce --k 2 --seeds 3 --steps " +
                       std::to_string(kLearnSteps) + " --set num_evals=2 --jobs 2 --out " + dir)
              .status == 0);
  // The median final evaluation of three seeds, against a random policy's return of about 22.
  std::vector<double> finals;
  for (int seed = 0; seed < 3; ++seed) {
    const std::string run_dir = dir + "/CartPole-v1/fixed-k2/seed" + std::to_string(seed);
    const auto config = nlohmann::json::parse(orthorl::read_file(run_dir + "/config.json"));
    CHECK(config.at("algorithm") == "reinforce");
    const auto summary = nlohmann::json::parse(orthorl::read_file(run_dir + "/summary.json"));
    finals.push_back(summary.at("final_eval_return").get<double>());
  }
  std::sort(finals.begin(), finals.end());
  INFO("final eval returns " << finals[0] << ", " << finals[1] << ", " << finals[2]);
  CHECK(finals[1] >= kLearnedReturn);
  const Output report =
      run(exe, "report " + dir + " --no-plots --resamples 100 --curve-resamples 10");
  INFO(report.text);
  CHECK(report.status == 0);
  CHECK(report.text.find("CartPole-v1") != std::string::npos);
}

TEST_CASE("example 05_reinforce: a run killed with SIGKILL resumes bit-identically") {
  // The agent's archive() must hold everything its future depends on.
  const std::string full = tmpdir("reinforce_full"), cut = tmpdir("reinforce_cut");
  const auto args = [](const std::string& out) {
    return std::vector<std::string>{"train",
                                    "--preset",
                                    "cartpole-reinforce",
                                    "--seed",
                                    "1",
                                    "--steps",
                                    "40000",
                                    "--set",
                                    "num_evals=10",
                                    "--set",
                                    "test_envs=8",
                                    "--set",
                                    "checkpoint_every_evals=1",
                                    "--out",
                                    out};
  };
  const std::string exe = example("05_reinforce");
  REQUIRE(testing::wait_exit(testing::start_process(exe, args(full), "/dev/null")) == 0);
  const pid_t pid = testing::start_process(exe, args(cut), "/dev/null");
  REQUIRE(testing::wait_for([&] { return fs::exists(cut + "/checkpoint/state.ckpt"); }, 120));
  ::kill(pid, SIGKILL);
  CHECK(testing::wait_exit(pid) == 128 + SIGKILL);
  auto resume = args(cut);
  resume.push_back("--resume");
  REQUIRE(testing::wait_exit(testing::start_process(exe, resume, "/dev/null")) == 0);
  CHECK(testing::metrics_without_wall(full) == testing::metrics_without_wall(cut));
  CHECK(testing::state_without_wall(full) == testing::state_without_wall(cut));
}

TEST_CASE("example 05_reinforce: an env without discrete actions is refused before any file") {
  const std::string dir = tmpdir("reinforce_box");
  const Output out =
      run(example("05_reinforce"),
          "train --preset cartpole-reinforce --set env=Pendulum-v1 --out " + dir, true);
  CHECK(out.status == 2);
  CHECK(out.text.find("Pendulum-v1 has Box(1,)") != std::string::npos);
  CHECK(!fs::exists(dir));
}

TEST_CASE("a quoted line matches its printed line up to round-off and 2%, and nothing else") {
  CHECK(same_line("  step    5  err 1.110e-16  loss 0.00072",
                  "  step    5  err 6.661e-16  loss 0.00073"));
  CHECK_FALSE(same_line("  step    5  loss 0.00072", "  step    5  loss 0.00075"));
  CHECK_FALSE(same_line("  step    5  loss 0.00072", "  step    6  loss 0.00072"));
  CHECK_FALSE(same_line("err 1.110e-16 holds", "err 1.110e-16 fails"));
  CHECK_FALSE(same_line("err 1.110e-16", "err 1.110e-10"));
  CHECK(quoted_in("b 1\nc 2\n", "a 0\nb 1\nc 2.01\nd\n"));
  CHECK_FALSE(quoted_in("b 1\nc 2\n", "b 1\nx\nc 2\n"));
}

TEST_CASE("docs/tutorial.md quotes what the examples print") {
  const auto quotes = tutorial_quotes("output");
  REQUIRE(quotes.size() >= 4);
#ifdef NDEBUG
  for (const auto& [name, text] : quotes) {
    INFO(name << " no longer prints the quoted block:\n" << text);
    CHECK(quoted_in(text, run(example(name)).text));
  }
#else
  MESSAGE("quotes are compared in Release builds only: other builds round differently");
#endif
}

TEST_CASE("docs/tutorial.md quotes the examples' source as it is") {
  const auto quotes = tutorial_quotes("source");
  REQUIRE(!quotes.empty());
  for (const auto& [path, text] : quotes) {
    INFO(path << " no longer holds the quoted code:\n" << text);
    CHECK(orthorl::read_file(std::string(ORTHORL_SOURCE_DIR) + "/" + path).find(text) !=
          std::string::npos);
  }
}
