// `orthorl theory`: the numerical checks of the paper's proposition (theory/), one line per
// check (name, claim, measured value, tolerance, PASS/FAIL) and a closing `N passed, N failed`
// line; --json prints the same as one JSON document with every figure and series, for
// tools/plot_theory.py (the closing line then goes to stderr). Exit status 0 only if every
// check passes.
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "theory/registry.hpp"

namespace orthorl::cli {

namespace {

struct TheoryArgs {
  bool json = false;
  std::string only;
};

// One check as a JSON object, with its part of the proposition.
nlohmann::ordered_json to_json(const theory::Check& c, const std::string& part) {
  nlohmann::ordered_json figures = nlohmann::ordered_json::object();
  for (const auto& [k, v] : c.figures) figures[k] = v;
  nlohmann::ordered_json series = nlohmann::ordered_json::object();
  for (const auto& [k, v] : c.series) series[k] = v;
  return {{"name", c.name},
          {"part", part},
          {"claim", c.claim},
          {"value", c.value},
          {"relation", theory::to_string(c.relation)},
          {"tolerance", c.tolerance},
          {"ok", c.ok},
          {"figures", figures},
          {"series", series}};
}

void run_theory(const TheoryArgs& a) {
  // The checks to run: all, or the one named (an unknown name is refused with the known ones).
  std::vector<const theory::CheckEntry*> entries;
  for (const theory::CheckEntry& e : theory::registry())
    if (a.only.empty() || e.name == a.only) entries.push_back(&e);
  if (entries.empty())
    throw InputError("theory --only: unknown check '" + a.only +
                                "'; accepted: " + theory::known_checks());
  // Run them, printing each line as its check finishes.
  int passed = 0, failed = 0;
  nlohmann::ordered_json checks = nlohmann::ordered_json::array();
  for (const theory::CheckEntry* e : entries) {
    const theory::Check c = e->run();
    if (c.ok)
      ++passed;
    else
      ++failed;
    if (a.json) {
      checks.push_back(to_json(c, e->part));
      continue;
    }
    std::printf("%-23s %s | value %s %s %s | %s\n", c.name.c_str(), c.claim.c_str(),
                theory::format_number(c.value).c_str(), theory::to_string(c.relation),
                theory::format_number(c.tolerance).c_str(), c.ok ? "PASS" : "FAIL");
    std::fflush(stdout);
  }
  // The closing count: on stdout after the lines, on stderr after JSON (stdout stays one document).
  if (a.json) {
    const nlohmann::ordered_json doc = {{"checks", checks}, {"passed", passed}, {"failed", failed}};
    std::printf("%s\n", doc.dump(1).c_str());
  }
  std::fprintf(a.json ? stderr : stdout, "%d passed, %d failed\n", passed, failed);
  // The outcome is printed: exit status 1 without a further message.
  if (failed > 0) throw CLI::RuntimeError(1);
}

}  // namespace

void add_theory_command(CLI::App& app) {
  auto args = std::make_shared<TheoryArgs>();
  CLI::App* sub = app.add_subcommand(
      "theory", "numerical checks of the paper's proposition; exit status 1 if one fails");
  sub->add_flag("--json", args->json, "print the checks as JSON, with figures and series");
  sub->add_option("--only", args->only, "run one check: " + theory::known_checks());
  sub->callback([args] { run_theory(*args); });
}

}  // namespace orthorl::cli
