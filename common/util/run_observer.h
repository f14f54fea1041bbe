#pragma once
// What a library caller (the Python package, pipelines/python) sees of a long run and how it
// stops one: progress reports, and a stop request polled at checkpoints. The executables
// install no observer (they stop on a signal; atomic outputs leave nothing half-written).
//
// An observer belongs to the thread that installs it (ObserveRun): two runs on two threads
// each see their own. Checkpoints are on the calling thread only (ProgressBar::update,
// ProgressStep, and the stages' loops between parallel steps); the TBB workers never poll,
// so a stop request takes effect at the caller's next checkpoint, and the run unwinds by the
// exception Interrupted like any failure: every output is atomic (common/io/atomic_output.h),
// so a stopped run leaves no partial file, and the files it finished stay valid for a rerun.
#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace ebcs {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  // `step` ("sampling", "triangulation", ...) has `done` of `total` units (total 1 for a step
  // without a count: 0 when it starts, 1 when it ends).
  virtual void progress(const std::string& step, int64_t done, int64_t total) {}
  // A note or warning the run would print on stderr (ebcs::note, ebcs::warn; without the
  // program's name): with an observer installed it goes here instead.
  virtual void message(const std::string& text, bool warning) {}
  // True to stop the run at the next checkpoint. Polled at most every kPollSeconds.
  virtual bool stop_requested() = 0;
  static constexpr double kPollSeconds = 0.02;
};

// The run was stopped by its observer (RunObserver::stop_requested).
struct Interrupted : std::runtime_error {
  Interrupted() : std::runtime_error("interrupted") {}
};

// Installs `observer` on this thread for the scope (nested scopes restore the outer one).
class ObserveRun {
 public:
  explicit ObserveRun(RunObserver* observer);
  ~ObserveRun();
  ObserveRun(const ObserveRun&) = delete;
  ObserveRun& operator=(const ObserveRun&) = delete;

 private:
  RunObserver* previous_;
  std::atomic<bool>* previous_stop_;
  std::atomic<bool> stop_{false};  // set once a stop request was seen (StopToken)
};

// A run's stop, for loops on worker threads (which see no observer), e.g. ebcs-verify's
// planners, one cage per task: taken on the calling thread before the parallel loop
// (current_stop()), requested() polls the observer on that thread and reads the flag a
// checkpoint or a poll set on any other; it never throws. Empty (never requested) without an
// observer.
class StopToken {
 public:
  bool requested() const;
  void throw_if_requested() const;  // Interrupted

 private:
  friend StopToken current_stop();
  std::atomic<bool>* flag_ = nullptr;
};
StopToken current_stop();

// Throws Interrupted if this thread's observer asks to stop (polled at most every
// kPollSeconds; a no-op without an observer or on another thread).
void checkpoint();
// This thread's observer, or nullptr.
RunObserver* current_observer();
// Reports progress to this thread's observer, then checkpoint().
void report_progress(const std::string& step, int64_t done, int64_t total);
// Reports progress without a checkpoint (never throws: for destructors and finish()).
void notify_progress(const std::string& step, int64_t done, int64_t total) noexcept;

}  // namespace ebcs
