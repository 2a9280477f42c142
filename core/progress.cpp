#include "core/progress.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace trotlab {

Progress::Progress(std::string label, long total, bool show)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(show && ::isatty(2) == 1) {}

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

namespace {
double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
std::string duration(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}
}  // namespace

BatchProgress::BatchProgress(std::string label, long total, bool summary)
    : label_(std::move(label)),
      total_(total),
      tty_(::isatty(2) == 1),
      summary_(summary),
      t0_(nowSeconds()) {}

BatchProgress::~BatchProgress() { finish(); }

std::string BatchProgress::line(long done, long failed, bool final) const {
  const double elapsed = nowSeconds() - t0_;
  std::string s = label_ + ": " + std::to_string(done) + "/" + std::to_string(total_) +
                  " runs, " + std::to_string(failed) + " fell or diverged, " +
                  duration(elapsed) + " elapsed";
  if (!final && done > 0 && done < total_) {
    s += ", ~" + duration(elapsed / done * (total_ - done)) + " left";
  }
  return s;
}

void BatchProgress::update(long done, long failed) {
  done_ = done;
  failed_ = failed;
  if (!tty_) return;
  std::fprintf(stderr, "\r%s\033[K", line(done, failed, false).c_str());
  std::fflush(stderr);
}

void BatchProgress::finish() {
  if (finished_) return;
  finished_ = true;
  if (tty_) std::fprintf(stderr, "\r%s\033[K\n", line(done_, failed_, true).c_str());
  else if (summary_) std::fprintf(stderr, "%s\n", line(done_, failed_, true).c_str());
}

}  // namespace trotlab
