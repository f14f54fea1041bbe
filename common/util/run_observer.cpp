#include "common/util/run_observer.h"

#include <chrono>

namespace ebcs {
namespace {

struct ThreadObserver {
  RunObserver* observer = nullptr;
  std::chrono::steady_clock::time_point last_poll{};
};
thread_local ThreadObserver current;

}  // namespace

ObserveRun::ObserveRun(RunObserver* observer) : previous_(current.observer) {
  current.observer = observer;
  current.last_poll = {};
}

ObserveRun::~ObserveRun() { current.observer = previous_; }

void checkpoint() {
  if (!current.observer) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - current.last_poll).count() < RunObserver::kPollSeconds)
    return;
  current.last_poll = now;
  if (current.observer->stop_requested()) throw Interrupted();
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
