#pragma once
// Progress on stderr for long work, shown only when stderr is a terminal.
#include <string>

namespace trotlab {

class Progress {
 public:
  /// `show`: false keeps it quiet even on a terminal.
  Progress(std::string label, long total, bool show = true);
  ~Progress();
  void update(long done);
  void finish();

 private:
  std::string label_;
  long total_;
  bool enabled_;
  int last_percent_ = -1;
  bool finished_ = false;
};

/// Progress of a batch of runs: "label: 12/288 runs, 1 failed, 1m02s elapsed, ~4m10s left",
/// redrawn on stderr when it is a terminal; finish() prints a one-line summary (also when
/// stderr is not a terminal, if `summary` is set).
class BatchProgress {
 public:
  BatchProgress(std::string label, long total, bool summary);
  ~BatchProgress();
  void update(long done, long failed);
  void finish();

 private:
  std::string line(long done, long failed, bool final) const;
  std::string label_;
  long total_, done_ = 0, failed_ = 0;
  bool tty_, summary_, finished_ = false;
  double t0_;
};

}  // namespace trotlab
