// MedianReporter: Google Benchmark's console (or JSON) output, plus each benchmark's median CPU
// and wall time kept for a summary that the program prints after RunSpecifiedBenchmarks, so that ratios
// (projection / Linear, measured / peak) come from the medians of one and the same run.
// Without --benchmark_repetitions a benchmark has no median aggregate: its one run is used.
#pragma once

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace orthorl::bench {

class MedianReporter : public benchmark::BenchmarkReporter {
 public:
  // JSON output when the command line asks for it, the console table otherwise; construct it
  // before benchmark::Initialize, which removes the flags it recognises from argv.
  MedianReporter(int argc, char** argv) {
    bool json = false;
    for (int i = 1; i < argc; ++i) json |= std::string_view(argv[i]) == "--benchmark_format=json";
    if (json) {
      inner_ = std::make_unique<benchmark::JSONReporter>();
    } else {
      inner_ = std::make_unique<benchmark::ConsoleReporter>();
    }
    json_ = json;
  }

  bool ReportContext(const Context& context) override { return inner_->ReportContext(context); }

  // Forward every run, and keep the median (or the single run) of each benchmark in seconds.
  void ReportRuns(const std::vector<Run>& runs) override {
    inner_->ReportRuns(runs);
    for (const Run& r : runs) {
      const std::string name = r.run_name.str();
      const double unit = benchmark::GetTimeUnitMultiplier(r.time_unit);
      if ((r.run_type == Run::RT_Aggregate && r.aggregate_name == "median") ||
          (r.run_type == Run::RT_Iteration && r.repetitions <= 1)) {
        median_[name] = r.GetAdjustedCPUTime() / unit;
        median_wall_[name] = r.GetAdjustedRealTime() / unit;
      }
    }
  }

  void Finalize() override { inner_->Finalize(); }

  // Median CPU seconds per iteration of the named benchmark; NaN when it did not run.
  double seconds(const std::string& name) const {
    const auto it = median_.find(name);
    return it == median_.end() ? std::nan("") : it->second;
  }

  // Median wall-clock seconds per iteration (what a run on several threads gains); NaN likewise.
  double wall_seconds(const std::string& name) const {
    const auto it = median_wall_.find(name);
    return it == median_wall_.end() ? std::nan("") : it->second;
  }

  // Where the summary goes: stdout beside the console table, stderr when stdout holds JSON.
  std::FILE* summary_stream() const { return json_ ? stderr : stdout; }

 private:
  std::unique_ptr<benchmark::BenchmarkReporter> inner_;
  std::map<std::string, double> median_, median_wall_;
  bool json_ = false;
};

// Runs every registered benchmark through reporter: Initialize, the check for unrecognised
// arguments, the runs, Shutdown. False when an argument was not recognised. (The reporter is made
// before, because it reads --benchmark_format before Initialize consumes it.)
inline bool run_benchmarks(int& argc, char** argv, MedianReporter& reporter) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return false;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return true;
}

}  // namespace orthorl::bench
