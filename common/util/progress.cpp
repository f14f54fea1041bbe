#include "common/util/progress.h"

#include <errno.h>  // program_invocation_short_name (glibc)
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "common/util/run_observer.h"

namespace ebcs {

namespace {
const char* program() { return program_invocation_short_name; }
}  // namespace

double ProgressBar::line_interval() {
  const char* env = std::getenv("EBCS_PROGRESS_INTERVAL");
  if (env) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && v >= 0) return v;
  }
  return 5.0;
}

ProgressBar::ProgressBar(std::string label, int64_t total, bool quiet)
    : label_(std::move(label)),
      total_(total > 0 ? total : 1),
      style_(quiet                   ? Style::kNone
             : current_observer()    ? Style::kObserver
             : isatty(STDERR_FILENO) ? Style::kBar
                                     : Style::kLines),
      start_(std::chrono::steady_clock::now()),
      last_line_(start_) {
  if (style_ == Style::kObserver) report_progress(label_, 0, total_);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::print_line(int64_t done, bool last) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (last)
    std::fprintf(stderr, "%s: %s done (%lld/%lld) in %.1f s\n", program(), label_.c_str(),
                 (long long)done, (long long)total_, seconds);
  else
    std::fprintf(stderr, "%s: %s %d%% (%lld/%lld)\n", program(), label_.c_str(),
                 int(100 * done / total_), (long long)done, (long long)total_);
  std::fflush(stderr);
}

void ProgressBar::update(int64_t done) {
  if (finished_) return;
  if (style_ == Style::kNone) return checkpoint();
  done_ = done > total_ ? total_ : done;
  if (style_ == Style::kObserver) return report_progress(label_, done_, total_);
  if (style_ == Style::kLines) {
    const auto now = std::chrono::steady_clock::now();
    if (done_ < total_ &&
        std::chrono::duration<double>(now - last_line_).count() >= line_interval()) {
      last_line_ = now;
      print_line(done_, false);
    }
    return;
  }
  int permille = int(1000 * done_ / total_);
  if (permille == last_permille_) return;
  last_permille_ = permille;
  constexpr int kWidth = 40;
  int filled = permille * kWidth / 1000;
  std::fprintf(stderr, "\r%-12s [", label_.c_str());
  for (int i = 0; i < kWidth; ++i) std::fputc(i < filled ? '#' : '.', stderr);
  std::fprintf(stderr, "] %5.1f%%", permille / 10.0);
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (style_ == Style::kNone || finished_) return;
  if (style_ == Style::kObserver) {
    finished_ = true;
    // Only a bar that ran to its end is reported done (a failed step's bar is destroyed early).
    if (done_ == total_) notify_progress(label_, total_, total_);
    return;
  }
  if (style_ == Style::kLines) {
    finished_ = true;
    print_line(done_, true);
    return;
  }
  update(total_);
  std::fputc('\n', stderr);
  finished_ = true;
}

ProgressStep::ProgressStep(bool quiet, const std::string& start_text, std::string done_label)
    : quiet_(quiet), done_label_(std::move(done_label)), start_(std::chrono::steady_clock::now()) {
  if (!quiet_) report_progress(done_label_, 0, 1);
  else checkpoint();
  note(quiet_, start_text);
}

void ProgressStep::done() {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", seconds);
  note(quiet_, done_label_ + " done in " + buf + " s");
  if (!quiet_) report_progress(done_label_, 1, 1);
  else checkpoint();
}

void note(bool quiet, const std::string& text) {
  if (quiet) return;
  if (RunObserver* o = current_observer()) return o->message(text, false);
  std::fprintf(stderr, "%s: %s\n", program(), text.c_str());
  std::fflush(stderr);
}

void warn(bool quiet, const std::string& text) {
  if (quiet) return;
  if (RunObserver* o = current_observer()) return o->message(text, true);
  note(quiet, "warning: " + text);
}

}  // namespace ebcs
