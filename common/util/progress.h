#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
#include <cstdint>
#include <string>

namespace ebcs {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total, bool quiet);
  ~ProgressBar();
  void update(int64_t done);  // call from one thread
  void finish();

 private:
  std::string label_;
  int64_t total_;
  bool enabled_;
  int last_permille_ = -1;
  bool finished_ = false;
};

}  // namespace ebcs
