// The run observer (common/util/run_observer.h): checkpoints stop a run only when its own
// observer asks, on its own thread; a stop token carries the request to worker threads; progress
// and notes reach the observer; a stopped stage throws Interrupted and a run without a stop
// request is unchanged by being observed (the same complex).
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "common/io/complex_file.h"
#include "common/util/progress.h"
#include "common/util/run_observer.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

// Stops after `polls` polls (never, for -1); records what it was told.
struct CountingObserver : RunObserver {
  explicit CountingObserver(int polls) : stop_after(polls) {}
  bool stop_requested() override {
    ++polled;
    return stop_after >= 0 && polled > stop_after;
  }
  void progress(const std::string& step, int64_t done, int64_t total) override {
    steps.push_back(step + " " + std::to_string(done) + "/" + std::to_string(total));
  }
  void message(const std::string& text, bool warning) override {
    (warning ? warnings : notes).push_back(text);
  }
  int stop_after, polled = 0;
  std::vector<std::string> steps, notes, warnings;
};

// Waits out the poll interval, so that the next checkpoint polls.
void next_poll() {
  std::this_thread::sleep_for(std::chrono::duration<double>(RunObserver::kPollSeconds * 1.5));
}

TEST(RunObserver, CheckpointsStopOnlyWhenAsked) {
  EXPECT_NO_THROW(checkpoint());  // no observer
  CountingObserver never(-1), once(0);
  {
    ObserveRun scope(&never);
    next_poll();
    EXPECT_NO_THROW(checkpoint());
    EXPECT_EQ(never.polled, 1);
    EXPECT_NO_THROW(checkpoint());  // within the poll interval: not polled again
    EXPECT_EQ(never.polled, 1);
    {
      ObserveRun inner(&once);
      next_poll();
      EXPECT_THROW(checkpoint(), Interrupted);
      EXPECT_THROW(checkpoint(), Interrupted);  // once seen, the stop stays
    }
    next_poll();
    EXPECT_NO_THROW(checkpoint());  // the outer observer again
  }
  EXPECT_NO_THROW(checkpoint());
}

TEST(RunObserver, OtherThreadsNeverPollButSeeTheStopToken) {
  CountingObserver once(0);
  ObserveRun scope(&once);
  const StopToken stop = current_stop();
  std::atomic<int> thrown{0};
  std::thread other([&] {
    try {
      checkpoint();  // another thread has no observer: never stops here
    } catch (const Interrupted&) {
      ++thrown;
    }
  });
  other.join();
  EXPECT_EQ(thrown.load(), 0);
  EXPECT_EQ(once.polled, 0);
  bool seen_elsewhere = true;
  std::thread before([&] { seen_elsewhere = stop.requested(); });
  before.join();
  EXPECT_FALSE(seen_elsewhere);  // nothing seen yet
  next_poll();
  EXPECT_TRUE(stop.requested());  // polled here, on the observing thread
  std::thread after([&] { seen_elsewhere = stop.requested(); });
  after.join();
  EXPECT_TRUE(seen_elsewhere);
  EXPECT_THROW(stop.throw_if_requested(), Interrupted);
  EXPECT_FALSE(StopToken().requested());
}

TEST(RunObserver, ProgressAndNotesGoToTheObserver) {
  CountingObserver never(-1);
  ObserveRun scope(&never);
  {
    ProgressBar bar("sampling", 10, false);
    bar.update(4);
    bar.update(10);
  }
  {
    ProgressBar nested("nested", 10, true);  // quiet: a step that shows its own progress
    nested.update(5);
  }
  ProgressStep step(false, "triangulating", "triangulation");
  step.done();
  note(false, "a note");
  warn(false, "a warning");
  note(true, "quiet");
  EXPECT_EQ(never.steps, (std::vector<std::string>{"sampling 0/10", "sampling 4/10",
                                                   "sampling 10/10", "sampling 10/10",
                                                   "triangulation 0/1", "triangulation 1/1"}));
  ASSERT_EQ(never.notes.size(), 3u);  // the step's two lines and the note
  EXPECT_EQ(never.notes.back(), "a note");
  EXPECT_EQ(never.warnings, std::vector<std::string>{"a warning"});
}

SampleSet scene_samples(int64_t n) {
  SampleStageOptions so;
  so.part_file = test::data_path("parts/obj1.wkt");
  so.gripper_file = test::data_path("grippers/parallel_jaw_fig5.wkt");
  so.samples = n;
  so.seed = 2;
  return run_sample_stage(so);
}

TEST(RunObserver, AnObservedTriangulationIsTheSameAndAStoppedOneThrows) {
  const SampleSet samples = scene_samples(6000);
  const ComplexFile plain = run_triangulate_stage(samples, TriangulateStageOptions());
  CountingObserver never(-1);
  ComplexFile observed;
  {
    ObserveRun scope(&never);
    observed = run_triangulate_stage(samples, TriangulateStageOptions());
  }
  EXPECT_EQ(complex_content_sha256(observed), complex_content_sha256(plain));
  CountingObserver soon(0);
  ObserveRun scope(&soon);
  next_poll();
  EXPECT_THROW(run_triangulate_stage(samples, TriangulateStageOptions()), Interrupted);
}

TEST(RunObserver, AStoppedSamplingThrowsFromItsParallelLoop) {
  CountingObserver soon(0);
  ObserveRun scope(&soon);
  next_poll();
  EXPECT_THROW(scene_samples(20000), Interrupted);
}

}  // namespace
}  // namespace ebcs
