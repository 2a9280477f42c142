#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace trotlab {

Progress::Progress(std::string label, long total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(::isatty(2) == 1) {}

Progress::~Progress() { finish(); }

void Progress::update(long done) {
  if (!enabled_) return;
  const int percent = static_cast<int>(100 * done / total_);
  if (percent == last_percent_) return;
  last_percent_ = percent;
  std::fprintf(stderr, "\r%s: %3d%%", label_.c_str(), percent);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::fprintf(stderr, "\r%s: done\n", label_.c_str());
}

}  // namespace trotlab
