#include "rl/core/progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace orthorl::rl {

ProgressMode progress_mode(bool quiet) {
  if (quiet) return ProgressMode::kOff;
  return ::isatty(2) ? ProgressMode::kLive : ProgressMode::kLines;
}

Progress::Progress(ProgressMode mode) : mode_(mode), last_line_(std::chrono::steady_clock::now()) {}

void Progress::update(const std::string& text, bool milestone) {
  if (mode_ == ProgressMode::kLive) {
    // Carriage return, the text cut to the terminal's width (a wrapped line could not be
    // rewritten in place), then clear what a longer previous line left.
    winsize w{};
    const size_t width = ::ioctl(2, TIOCGWINSZ, &w) == 0 && w.ws_col > 1 ? w.ws_col - 1 : 200;
    std::fprintf(stderr, "\r%s\x1b[K", text.substr(0, width).c_str());
    std::fflush(stderr);
    line_open_ = true;
  } else if (mode_ == ProgressMode::kLines) {
    const auto now = std::chrono::steady_clock::now();
    if (!milestone && std::chrono::duration<double>(now - last_line_).count() < kLinePeriodSeconds)
      return;
    std::fprintf(stderr, "%s\n", text.c_str());
    std::fflush(stderr);
    last_line_ = now;
  }
}

void Progress::finish() {
  if (!line_open_) return;
  std::fprintf(stderr, "\n");
  std::fflush(stderr);
  line_open_ = false;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%lds", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

}  // namespace orthorl::rl
