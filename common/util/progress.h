#pragma once
// Progress of a long step on stderr, silent under --quiet. On a terminal it is a bar redrawn
// in place; when stderr is a file or a pipe (batch logs) it is a plain line every few seconds,
// "ebcs-synthesize: sampling 45% (90000/200000)", and one when the step ends. Under a
// RunObserver (common/util/run_observer.h) the reports, notes and warnings go to it instead of
// stderr, and every update is a checkpoint (also when quiet: a quiet bar is one nested in a
// step that shows its own).
#include <chrono>
#include <cstdint>
#include <string>

namespace ebcs {

class ProgressBar {
 public:
  ProgressBar(std::string label, int64_t total, bool quiet);
  ~ProgressBar();
  void update(int64_t done);  // call from one thread
  void finish();

  // Seconds between plain lines (default 5; the environment variable EBCS_PROGRESS_INTERVAL
  // overrides it, e.g. for tests).
  static double line_interval();

 private:
  enum class Style { kNone, kBar, kLines, kObserver };
  void print_line(int64_t done, bool last);

  std::string label_;
  int64_t total_;
  Style style_;
  int last_permille_ = -1;
  int64_t done_ = 0;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_line_;
};

// One step without a count to show (reading a file, building the complex): a line when it
// starts, "ebcs-triangulate: triangulating 200000 samples", and one when it ends,
// "ebcs-triangulate: triangulation done in 3.2 s" when done() is called (a step that fails is
// not reported as done). Silent under `quiet`.
class ProgressStep {
 public:
  ProgressStep(bool quiet, const std::string& start_text, std::string done_label);
  void done();

 private:
  bool quiet_;
  std::string done_label_;
  std::chrono::steady_clock::time_point start_;
};

// A note or warning on stderr, prefixed with the program's name, unless `quiet`:
// note(q, "results in x") -> "ebcs-synthesize: results in x";
// warn(q, "...") -> "ebcs-synthesize: warning: ...".
void note(bool quiet, const std::string& text);
void warn(bool quiet, const std::string& text);

}  // namespace ebcs
