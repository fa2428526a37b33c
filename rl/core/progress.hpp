// Progress on stderr for whoever watches a run or a sweep; never part of an output file, and
// stdout's machine-readable lines stay as they are.
//   kLive   stderr is a terminal: one line, rewritten in place
//   kLines  stderr is a file or a pipe (a sweep's log.txt, `2> log`): plain lines, at
//           milestones and at least every kLinePeriodSeconds, so a log grows at a readable pace
//   kOff    --quiet
#pragma once

#include <chrono>
#include <string>

namespace orthorl::rl {

enum class ProgressMode { kOff, kLive, kLines };

// kOff when quiet, else kLive when stderr is a terminal, else kLines.
ProgressMode progress_mode(bool quiet);

inline constexpr double kLinePeriodSeconds = 30;

class Progress {
 public:
  explicit Progress(ProgressMode mode = ProgressMode::kOff);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress() { finish(); }

  // Shows text: in place (live), or as a line when it is a milestone or a period has passed.
  void update(const std::string& text, bool milestone);
  // Ends a live line, so that what follows starts on a line of its own.
  void finish();

 private:
  ProgressMode mode_;
  bool line_open_ = false;
  std::chrono::steady_clock::time_point last_line_;
};

// "1m05s", "2h03m", "42s": a duration for a progress line.
std::string format_duration(double seconds);

}  // namespace orthorl::rl
