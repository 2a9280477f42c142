#pragma once
// Progress on stderr for long work, shown only when stderr is a terminal.
#include <string>

namespace trotlab {

class Progress {
 public:
  Progress(std::string label, long total);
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

}  // namespace trotlab
