#pragma once
// ebcs-synthesize's reuse policy (docs/design.md): each stage's file in the output folder is
// reused when its recorded parameters equal the ones this run would record, it was written by
// this ebcs version (a new version may compute other values from the same inputs, and nobody
// should need --force after an upgrade), and it is readable; anything else is redone. And the
// folder's summary, removed before the first stage file changes (SummaryGuard).
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/output_folder.h"
#include "common/io/samples_file.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"
#include "common/util/progress.h"
#include "pipelines/synthesize/steps.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"

namespace ebcs {

inline bool same_version(const std::string& file_version) { return file_version == EBCS_VERSION; }

// Whether the file at `path` can be reused: `check` reads it and compares (false: redo it).
// --force, a missing file and an unreadable or foreign one (InputError) are redone; a file
// that reads cleanly but holds numbers no stage writes (InvalidValueError) is refused.
template <typename F>
bool try_reuse(bool force, const std::string& path, F&& check) {
  if (force || !std::filesystem::exists(path)) return false;
  try {
    return check();
  } catch (const InvalidValueError& e) {
    // It reads cleanly but holds numbers no stage writes (a NaN pose, an order that is not the
    // filtration's): refused, not silently replaced, so that whatever changed it is noticed.
    throw InvalidValueError(std::string(e.what()) + "; --force redoes it");
  } catch (const InputError&) {
    return false;  // an unreadable or foreign file is simply redone
  }
}

std::map<std::string, std::string> wanted_sampling_parameters(const Inputs& in,
                                                              const SampleStageOptions& so,
                                                              const SynthesizeOptions& o);
bool samples_reusable(const SampleSet& file, const std::map<std::string, std::string>& wanted,
                      int64_t n);
bool complex_reusable(const ComplexFile& file, const SampleSet& samples,
                      const std::string& samples_hash, const TriangulateStageOptions& to);
bool filtration_reusable(const FiltrationFile& file, const std::string& complex_hash, double angle,
                         double force, int carve_cages);
bool cages_reusable(const CagesFile& file, const std::string& filtration_hash,
                    const std::map<std::string, std::string>& wanted, const std::string& fpath,
                    const std::string& complex_hash);

// The folder's summary.json (with cages.csv, verify.*, report.html) describes its stage files
// as a whole. It is removed, once and durably, just before the first stage file is replaced or
// removed, so a run that is killed or fails midway never leaves a summary beside stage files
// it does not describe; a rerun that reuses every file leaves it until the new one replaces it.
class SummaryGuard {
 public:
  SummaryGuard(std::string dir, bool quiet, SynthesizeResult& res)
      : dir_(std::move(dir)), quiet_(quiet), res_(res) {}
  void before_change() {
    std::call_once(once_, [&] {
      res_.invalidated = remove_run_summary(dir_);
      std::string names;
      for (const std::string& f : res_.invalidated) names += (names.empty() ? "" : ", ") + f;
      if (!names.empty())
        note(quiet_,
             "removed " + names + " of the earlier run in " + dir_ + " (its stage files change)");
    });
  }

 private:
  std::string dir_;
  bool quiet_;
  SynthesizeResult& res_;
  std::once_flag once_;
};

}  // namespace ebcs
