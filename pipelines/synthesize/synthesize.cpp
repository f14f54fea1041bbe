#include "pipelines/synthesize/synthesize.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>

#include "common/cages/centroid_tests.h"
#include "common/cages/ranking.h"
#include "common/geometry/shape_io.h"
#include "common/io/atomic_output.h"
#include "common/io/output_folder.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"
#include "common/util/json_number.h"
#include "common/util/progress.h"
#include "common/util/resources.h"
#include "common/util/run_observer.h"
#include "common/util/sha256.h"
#include "common/util/threads.h"
#include "common/util/timer.h"
#include "pipelines/synthesize/memory_model.h"
#include "pipelines/synthesize/reuse.h"
#include "pipelines/synthesize/steps.h"
#include "pipelines/synthesize/summary.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

// Test-only (docs/cli.md): with EBCS_TEST_FAIL_AFTER=<stage> the run fails (exit 1) right
// after that stage, so tests can check what a run that fails midway leaves in its folder.
// The stage's file is written by then (`pending`: its background write, waited for).
void test_failure_point(const char* stage, const std::shared_future<void>* pending = nullptr) {
  const char* v = std::getenv("EBCS_TEST_FAIL_AFTER");
  if (!v || std::string(v) != stage) return;
  if (pending && pending->valid()) pending->get();
  throw std::runtime_error(std::string("EBCS_TEST_FAIL_AFTER=") + stage +
                           ": failing after that stage, as asked (a test hook)");
}

// ---------------------------------------------------------------------------------------
// Steps 3 and 4: the stages.

SampleSet samples_step(const SynthesizeOptions& o, const Inputs& in, const std::string& path,
                       SynthesizeResult& res, SummaryGuard& guard) {
  const SampleStageOptions so = sample_options(o);
  const auto wanted = wanted_sampling_parameters(in, so, o);
  SampleSet samples;
  res.reused["samples"] = try_reuse(o.force, path, [&] {
    samples = read_samples(path);
    return samples_reusable(samples, wanted, o.samples);
  });
  if (res.reused["samples"]) {
    note(o.quiet, "samples: reused " + path);
    res.refinement = samples.refinement;
    return samples;
  }
  Timer t;
  if (o.refine > 0) {
    const PersistenceStageOptions po = persistence_options(o);
    RefineOptions ro = default_refine_options(o.samples);
    ro.rounds = o.refine;
    ro.first_fraction = o.refine_first_fraction;
    ro.time_budget = o.time_budget;
    samples = refine_samples(in.part, in.gripper, so, synthesis_angles(o), o.force_bound, po, ro);
  } else {
    samples = sample_poses(in.part, in.gripper, so);
  }
  record_input_files(o, samples);
  guard.before_change();
  write_samples(path, samples);
  res.refinement = samples.refinement;
  res.timings["sampling"] = t.seconds();
  if (auto w = kept_fewer_warning(o, samples)) res.warnings.push_back(*w);
  return samples;
}

std::string direction_file(const char* kind, size_t k) {
  return std::string(kind) + "-" + std::to_string(k) + ".h5";
}

// Whether direction k's cages file can be reused as it is (then `cages` holds it).
bool reusable_cages(const SynthesizeOptions& o, size_t k, double angle,
                    const std::string& complex_hash, CagesFile& cages) {
  const std::string fpath = o.out_dir + "/" + direction_file("filtration", k),
                    cpath = o.out_dir + "/" + direction_file("cages", k);
  const std::string fhash = filtration_content_sha256(complex_hash, {angle}, o.force_bound, o.carve_cages);
  return try_reuse(o.force, cpath, [&] {
    cages = read_cages(cpath);
    return cages_reusable(cages, fhash, persistence_parameter_text(persistence_options(o)), fpath,
                          complex_hash);
  });
}

// Fills `complex` (reused, or computed); a computed complex is written to `path` in the
// background (`write`) while the directions are computed: the write (about 120 MB with
// checksums at 200k) only reads `complex`. Every later file waits for it (directions_step), so
// no direction's file is published before the complex it comes from, and a failed write
// (a full disk) fails the run before anything else is replaced.
//
// Reusing the complex, it checks every direction's cages file; `reusable` gets one entry per
// direction (the file when it can be reused), so that directions_step reads none again.
void complex_step(const SynthesizeOptions& o, const SampleSet& samples, const std::string& path,
                  SynthesizeResult& res, SummaryGuard& guard, ComplexFile& complex,
                  std::shared_future<void>& write,
                  std::vector<std::optional<CagesFile>>& reusable) {
  TriangulateStageOptions to;
  to.quiet = o.quiet;
  const std::string samples_hash = samples_content_sha256(samples);
  res.stage_hashes["samples.h5"] = samples_hash;
  // The header decides reuse. The arrays (about 120 MB at 200k) are read only when some
  // direction has no reusable cages file: a rerun that reuses every direction (a sweep's cell
  // summary) reads a few kB of the complex. Arrays that cannot be read redo the complex, as
  // any unreadable stage file does.
  res.reused["complex"] = try_reuse(o.force, path, [&] {
    complex = read_complex_header(path);
    return complex_reusable(complex, samples, samples_hash, to);
  });
  if (res.reused["complex"]) {
    const std::vector<double> angles = synthesis_angles(o);
    const std::string complex_hash = complex_content_sha256(complex);
    bool arrays_needed = false;
    reusable.assign(angles.size(), std::nullopt);
    for (size_t k = 0; k < angles.size(); ++k) {
      CagesFile cages;
      if (reusable_cages(o, k, angles[k], complex_hash, cages))
        reusable[k] = std::move(cages);
      else
        arrays_needed = true;
    }
    if (arrays_needed)
      res.reused["complex"] = try_reuse(o.force, path, [&] {
        complex = read_complex(path);
        return complex_reusable(complex, samples, samples_hash, to);
      });
    if (!res.reused["complex"]) reusable.clear();  // a new complex: directions_step checks
  }
  if (res.reused["complex"]) {
    note(o.quiet, "complex: reused " + path);
    return;
  }
  note(o.quiet, "triangulating " + std::to_string(samples.size()) + " samples");
  if (!o.quiet) report_progress("triangulation", 0, 1);
  Timer t;
  complex = run_triangulate_stage(samples, to);
  if (!o.quiet) report_progress("triangulation", 1, 1);
  guard.before_change();
  write = std::async(std::launch::async, [path, &complex] { write_complex(path, complex); })
              .share();
  res.timings["triangulation"] = t.seconds();
  note(o.quiet, "triangulation done in " +
                    number_text(std::round(res.timings["triangulation"] * 10) / 10) + " s");
}

// Filtration and persistence per direction, directions in parallel; each direction holds only
// its own order while it runs. Fills res.cages.directions and res.runs in angle order.
// `checked`: complex_step's reuse check of each direction's cages file (empty: not made).
// What every direction of directions_step shares.
struct DirectionWork {
  const SynthesizeOptions& o;
  const ComplexFile& complex;
  const std::shared_future<void>& complex_written;
  const PersistenceStageOptions& po;
  const std::string& complex_hash;
  const CollisionChecker& checker;  // the cages' (SceneCheckers::cages)
  const CollisionChecker& carving;  // the walls' and carving's (SceneCheckers::carving)
  SharedWalls& walls;
  // The centroid tests every direction's carving and cages share (null when every direction
  // is reused).
  const CentroidTests* centroids;
  SummaryGuard& guard;
};

// Direction k: its cages file reused (`checked`, or the reuse check here), else its
// filtration reused or computed (and written while persistence runs), then its persistence.
DirectionCages one_direction(const DirectionWork& w, size_t k, double angle,
                             std::optional<CagesFile>* checked, DirectionRun& run) {
  const SynthesizeOptions& o = w.o;
  run.angle_deg = angle;
  run.filtration_file = direction_file("filtration", k);
  run.cages_file = direction_file("cages", k);
  const std::string fpath = o.out_dir + "/" + run.filtration_file,
                    cpath = o.out_dir + "/" + run.cages_file;
  const std::string fhash =
      filtration_content_sha256(w.complex_hash, {angle}, o.force_bound, o.carve_cages);
  CagesFile cages;
  if (!checked) {
    run.persistence_reused = reusable_cages(o, k, angle, w.complex_hash, cages);
  } else if ((run.persistence_reused = checked->has_value())) {
    cages = std::move(**checked);
  }
  run.filtration_content_sha256 = fhash;
  if (run.persistence_reused) {
    run.cages_content_sha256 = cages_content_sha256(cages);
    run.filtration_reused = true;
    return std::move(cages.directions[0]);
  }
  // complex_step read the arrays when its check found a direction to compute.
  if (!w.complex.arrays_read)
    throw std::logic_error("directions_step: the complex's arrays were not read");
  FiltrationFile ff;
  run.filtration_reused = try_reuse(o.force, fpath, [&] {
    ff = read_filtration(fpath);
    if (!filtration_reusable(ff, w.complex_hash, angle, o.force_bound, o.carve_cages))
      return false;
    check_filtration_matches(fpath, 0, ff.directions[0], w.complex.complex);
    return true;
  });
  // The filtration file is written while persistence runs (both only read `ff`).
  std::future<void> filtration_write;
  if (!run.filtration_reused) {
    Timer t;
    ff = direction_filtration(w.complex, o, angle, w.walls.get(), w.centroids, &w.carving,
                              w.walls.candidates());
    if (w.complex_written.valid()) w.complex_written.get();  // rethrows its error
    w.guard.before_change();
    if (o.filtration_files) {
      filtration_write =
          std::async(std::launch::async, [fpath, &ff] { write_filtration(fpath, ff); });
    } else {
      // Not written (summary.json still names it and its content hash: a run's summary does
      // not depend on what it keeps). An earlier file of this name belongs to other inputs
      // (it was not reusable), so it goes rather than lie beside the new cages.
      std::error_code ec;
      fs::remove(fpath, ec);
      if (ec) throw std::runtime_error(fpath + ": cannot remove the earlier file: " + ec.message());
    }
    run.timings["filtration"] = t.seconds();
  }
  Timer t;
  PersistenceStageOptions po = w.po;
  po.centroid_tests = w.centroids;
  CagesFile out = direction_cages(w.complex, ff.directions[0], w.checker, po, fhash);
  if (filtration_write.valid()) filtration_write.get();  // its error, if any, is the run's
  ff = FiltrationFile();
  run.cages_content_sha256 = cages_content_sha256(out);
  if (w.complex_written.valid()) w.complex_written.get();  // (a reused filtration did not wait)
  w.guard.before_change();
  write_cages(cpath, out);
  run.timings["persistence"] = t.seconds();
  return std::move(out.directions[0]);
}

void directions_step(const SynthesizeOptions& o, const ComplexFile& complex,
                     const std::shared_future<void>& complex_written,
                     std::vector<std::optional<CagesFile>>& checked,
                     const std::vector<double>& angles, SynthesizeResult& res,
                     SummaryGuard& guard) {
  const PersistenceStageOptions po = persistence_options(o);
  const std::string complex_hash = complex_content_sha256(complex);
  res.stage_hashes["complex.h5"] = complex_hash;
  const SceneCheckers checkers(complex);
  const size_t m = angles.size();
  std::vector<DirectionCages> per(m);
  res.runs.assign(m, DirectionRun());
  // One direction shows no bar on a terminal; an observer (the Python package) sees it.
  ProgressBar bar("directions", int64_t(m), o.quiet || (m < 2 && !current_observer()));
  if (m == 1)
    note(o.quiet, "filtration and persistence of direction " + format_number(angles[0]) + " deg");
  std::atomic<int64_t> done{0};
  std::mutex bar_mutex;
  // Computed by the first direction that needs a filtration.
  SharedWalls walls(complex, &checkers.carving());
  // Made only when some direction needs its cages computed (a byte a tetrahedron).
  std::unique_ptr<CentroidTests> centroids;
  if (complex.arrays_read)
    centroids = std::make_unique<CentroidTests>(complex.complex, checkers.cages());
  const DirectionWork work{o,
                           complex,
                           complex_written,
                           po,
                           complex_hash,
                           checkers.cages(),
                           checkers.carving(),
                           walls,
                           centroids.get(),
                           guard};
  tbb::parallel_for(size_t(0), m, [&](size_t k) {
    checkpoint();  // a stop request (common/util/run_observer.h), on the caller's thread
    per[k] = one_direction(work, k, angles[k], checked.empty() ? nullptr : &checked[k],
                           res.runs[k]);
    const int64_t d = ++done;
    std::lock_guard<std::mutex> lock(bar_mutex);
    bar.update(d);
  });
  bar.finish();
  for (size_t k = 0; k < m; ++k) {
    res.cages.directions.push_back(std::move(per[k]));
    res.stage_hashes[res.runs[k].filtration_file] = res.runs[k].filtration_content_sha256;
    res.stage_hashes[res.runs[k].cages_file] = res.runs[k].cages_content_sha256;
  }
  res.reused["filtration"] = std::all_of(res.runs.begin(), res.runs.end(),
                                         [](const DirectionRun& r) { return r.filtration_reused; });
  res.reused["persistence"] = std::all_of(
      res.runs.begin(), res.runs.end(), [](const DirectionRun& r) { return r.persistence_reused; });
  res.cages.parameters = persistence_parameter_text(po);
}

// A rerun with fewer directions leaves filtration-k.h5 / cages-k.h5 with k >= M from the
// earlier run; they describe directions this run does not have, so they go.
std::vector<std::string> remove_stale_direction_files(const std::string& dir, size_t m,
                                                      SummaryGuard& guard) {
  static const std::regex name("(filtration|cages)-([0-9]+)\\.h5");
  std::vector<std::string> removed;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    std::smatch match;
    const std::string file = e.path().filename().string();
    if (!std::regex_match(file, match, name)) continue;
    if (match[2].str().size() > 9 || std::stoull(match[2].str()) < m) continue;
    guard.before_change();
    std::error_code ec;
    if (fs::remove(e.path(), ec)) removed.push_back(file);
  }
  std::sort(removed.begin(), removed.end());
  return removed;
}

// Stage times that add up to "total": the directions run in parallel, so when their summed
// stage times exceed the wall time of the directions step, filtration and persistence share
// that wall time in proportion; "other" is the rest (reading inputs and reused files, reuse
// checks, hashing, cleanup).
void finish_timings(SynthesizeResult& res, double directions_wall, double total) {
  std::optional<double> f, p;
  for (const DirectionRun& r : res.runs) {
    if (r.timings.count("filtration")) f = f.value_or(0) + r.timings.at("filtration");
    if (r.timings.count("persistence")) p = p.value_or(0) + r.timings.at("persistence");
  }
  add_direction_timings(res.timings, f, p, directions_wall);
  add_total_timings(res.timings, total);
}

}  // namespace

SynthesizeResult run_synthesis(const SynthesizeOptions& given) {
  validate_options(given);  // before anything is read or written
  SynthesizeOptions o = resolved_options(given);
  {
    // The output folder and the files the run writes there: refused now (exit 2), not after
    // the whole computation.
    std::vector<std::string> names = {"samples.h5", "complex.h5", "summary.json", "cages.csv",
                                      FolderLock::kFileName};
    for (size_t k = 0; k < synthesis_angles(o).size(); ++k) {
      names.push_back("filtration-" + std::to_string(k) + ".h5");
      names.push_back("cages-" + std::to_string(k) + ".h5");
    }
    check_output_folder("--out", o.out_dir, names);
  }
  Timer total;
  SynthesizeResult res;
  res.out_dir = o.out_dir;
  const std::vector<double> angles = synthesis_angles(o);
  // The memory a run of this size needs, told before anything is read or written (exit 2, or a
  // warning under --force). Directions run in parallel, up to the threads.
  const size_t threads =
      run_threads();
  const int parallel = int(std::min(angles.size(), threads));
  check_memory(synthesize_peak_bytes(o.samples, parallel), "--samples", o.samples, o.force,
               o.quiet);
  const Inputs in = read_inputs(o);  // bad inputs are refused before the folder is made
  resolve_scene_defaults(o, in);
  check_sizes(o, in, res);
  for (const std::string& w : res.warnings) warn(o.quiet, w);
  const size_t early_warnings = res.warnings.size();
  fs::create_directories(o.out_dir);
  const std::string dir = o.out_dir;
  // One writer per folder, for the whole run (the caller keeps res.lock while it writes more).
  res.lock = std::make_shared<FolderLock>(dir, o.lock, o.quiet, "ebcs-synthesize");
  SummaryGuard guard(dir, o.quiet, res);

  SampleSet samples = samples_step(o, in, dir + "/samples.h5", res, guard);
  test_failure_point("samples");
  ComplexFile complex;
  // Declared after `complex`: an exception unwinding from here waits for the write to end
  // before `complex` goes.
  std::shared_future<void> complex_write;
  std::vector<std::optional<CagesFile>> reusable_cages_files;
  complex_step(o, samples, dir + "/complex.h5", res, guard, complex, complex_write,
               reusable_cages_files);
  test_failure_point("complex", &complex_write);
  samples = SampleSet();  // the complex carries all later stages need
  Timer directions_time;
  directions_step(o, complex, complex_write, reusable_cages_files, angles, res, guard);
  const double directions_wall = directions_time.seconds();
  res.removed = remove_stale_direction_files(dir, angles.size(), guard);
  for (const std::string& f : res.removed)
    note(o.quiet, "removed " + dir + "/" + f + " (a direction of an earlier run)");
  res.ranking = rank_directions(res.cages.directions);

  if (std::none_of(res.cages.directions.begin(), res.cages.directions.end(),
                   [](const DirectionCages& d) { return !d.cages.empty(); }))
    res.warnings.push_back(no_cage_warning(o, res.cages.directions));
  for (size_t i = early_warnings; i < res.warnings.size(); ++i) warn(o.quiet, res.warnings[i]);

  if (complex_write.valid()) complex_write.get();  // written (or its error) before the summary
  finish_timings(res, directions_wall, total.seconds());
  res.summary_json = summary_json(o, complex, res);
  write_text_atomically(dir + "/summary.json", res.summary_json);
  write_text_atomically(dir + "/cages.csv", cages_csv(res));
  if (!o.keep_lock) res.lock.reset();  // a later call into this folder must not wait on it
  return res;
}

}  // namespace ebcs
