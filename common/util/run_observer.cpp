#include "common/util/run_observer.h"

#include <chrono>

namespace ebcs {
namespace {

struct ThreadObserver {
  RunObserver* observer = nullptr;
  std::atomic<bool>* stop = nullptr;
  std::chrono::steady_clock::time_point last_poll{};
};
thread_local ThreadObserver current;

// Polls this thread's observer (at most every kPollSeconds) and records a stop request in the
// run's flag. False without an observer.
bool poll() {
  if (!current.observer) return false;
  if (current.stop->load(std::memory_order_relaxed)) return true;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - current.last_poll).count() < RunObserver::kPollSeconds)
    return false;
  current.last_poll = now;
  if (!current.observer->stop_requested()) return false;
  current.stop->store(true, std::memory_order_relaxed);
  return true;
}

}  // namespace

ObserveRun::ObserveRun(RunObserver* observer)
    : previous_(current.observer), previous_stop_(current.stop) {
  current.observer = observer;
  current.stop = &stop_;
  current.last_poll = {};
}

ObserveRun::~ObserveRun() {
  current.observer = previous_;
  current.stop = previous_stop_;
}

void checkpoint() {
  if (poll()) throw Interrupted();
}

StopToken current_stop() {
  StopToken t;
  if (current.observer) t.flag_ = current.stop;
  return t;
}

bool StopToken::requested() const {
  if (!flag_) return false;
  if (current.stop == flag_) {
    try {
      return poll();
    } catch (...) {
      flag_->store(true, std::memory_order_relaxed);  // an observer that fails stops the run
      return true;
    }
  }
  return flag_->load(std::memory_order_relaxed);
}

void StopToken::throw_if_requested() const {
  if (requested()) throw Interrupted();
}

RunObserver* current_observer() { return current.observer; }

void report_progress(const std::string& step, int64_t done, int64_t total) {
  if (!current.observer) return;
  current.observer->progress(step, done, total);
  checkpoint();
}

void notify_progress(const std::string& step, int64_t done, int64_t total) noexcept {
  if (!current.observer) return;
  try {
    current.observer->progress(step, done, total);
  } catch (...) {
    // A progress display that fails must not end the run from a destructor.
  }
}

}  // namespace ebcs
