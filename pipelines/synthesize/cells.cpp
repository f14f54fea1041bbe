#include "pipelines/synthesize/cells.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <filesystem>
#include <future>
#include <mutex>
#include <set>
#include <sstream>

#include "common/cages/ranking.h"
#include "common/io/atomic_output.h"
#include "common/io/output_folder.h"
#include "common/util/errors.h"
#include "common/util/json_number.h"
#include "common/util/progress.h"
#include "common/util/resources.h"
#include "common/util/threads.h"
#include "common/util/timer.h"
#include "pipelines/synthesize/memory_model.h"
#include "pipelines/synthesize/steps.h"
#include "pipelines/synthesize/summary.h"
#include "stages/triangulate/triangulate_stage.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

// The cell's options: the run's, with the cell's direction options.
SynthesizeOptions cell_options(const SynthesizeOptions& base, const CellRun& cell) {
  SynthesizeOptions o = base;
  const SynthesizeOptions& c = cell.options;
  o.out_dir = cell.out_dir;
  o.mode = c.mode;
  o.direction = c.direction;
  o.directions = c.directions;
  o.angle_limit = c.angle_limit;
  o.center = c.center;
  o.angles = c.angles;
  o.given = c.given;
  return o;
}

// A distinct direction of the run: its angle, the modes whose persistence some cell needs,
// and what was computed for it.
struct Direction {
  double angle_deg = 0;
  bool mode[kForceModes] = {false, false};
  std::string filtration_file, filtration_hash;
  std::string cages_file[kForceModes], cages_hash[kForceModes];
  DirectionCages cages[kForceModes];
  std::map<std::string, double> timings;
};

}  // namespace

namespace {

// Every cell's options, resolved and checked before anything is read or written.
std::vector<SynthesizeOptions> checked_cell_options(const SynthesizeOptions& base,
                                                    const std::vector<CellRun>& cell_runs) {
  std::vector<SynthesizeOptions> opts;
  std::set<std::string> folders;
  for (size_t i = 0; i < cell_runs.size(); ++i) {
    SynthesizeOptions o = cell_options(base, cell_runs[i]);
    try {
      validate_options(o);
    } catch (const UsageError& e) {
      throw UsageError("--cells: cell " + std::to_string(i + 1) + " (" + o.out_dir +
                       "): " + e.what());
    }
    const std::string key = fs::weakly_canonical(fs::absolute(o.out_dir)).string();
    if (!folders.insert(key).second)
      throw UsageError("--cells: two cells write into " + o.out_dir);
    opts.push_back(resolved_options(o));
  }
  return opts;
}

// The distinct directions, in the order the cells first name them, with their file names;
// `index[i][k]` is cell i's k-th direction.
std::vector<Direction> distinct_directions(const SynthesizeOptions& base,
                                           const std::vector<SynthesizeOptions>& opts,
                                           std::vector<std::vector<size_t>>& index) {
  std::vector<Direction> dirs;
  index.assign(opts.size(), {});
  for (size_t i = 0; i < opts.size(); ++i) {
    for (double a : synthesis_angles(opts[i])) {
      auto it = std::find_if(dirs.begin(), dirs.end(),
                             [&](const Direction& d) { return d.angle_deg == a; });
      if (it == dirs.end()) {
        dirs.emplace_back();
        dirs.back().angle_deg = a;
        it = dirs.end() - 1;
      }
      it->mode[int(opts[i].mode)] = true;
      index[i].push_back(size_t(it - dirs.begin()));
    }
  }
  for (size_t k = 0; k < dirs.size(); ++k) {
    const std::string d = "-d" + std::to_string(k) + ".h5";
    if (base.filtration_files) dirs[k].filtration_file = "filtration" + d;
    for (int m = 0; m < kForceModes; ++m)
      if (dirs[k].mode[m])
        dirs[k].cages_file[m] = std::string("cages-") + force_mode_name(ForceMode(m)) + d;
  }
  return dirs;
}

// The shared folder and every cell's: writable, and what is there may be replaced.
void check_cell_folders(const SynthesizeOptions& base, const std::vector<Direction>& dirs,
                        const std::vector<SynthesizeOptions>& opts) {
  std::vector<std::string> names = {"samples.h5", "complex.h5", "cells.json",
                                    FolderLock::kFileName};
  for (const Direction& d : dirs) {
    if (!d.filtration_file.empty()) names.push_back(d.filtration_file);
    for (int m = 0; m < kForceModes; ++m)
      if (!d.cages_file[m].empty()) names.push_back(d.cages_file[m]);
  }
  check_output_folder("--out", base.out_dir, names);
  for (const SynthesizeOptions& o : opts)
    check_output_folder("--cells", o.out_dir, {"summary.json", "cages.csv"});
}

// Each distinct direction, in parallel: its filtration once, its persistence once per mode
// asked of it, its files written (each after the complex file, which `complex_write` writes).
void compute_directions(const SynthesizeOptions& base, const ComplexFile& complex,
                        const std::string& complex_hash, std::shared_future<void> complex_write,
                        std::vector<Direction>& dirs) {
  const std::string& dir = base.out_dir;
  const SceneCheckers checkers(complex);
  ProgressBar bar("directions", int64_t(dirs.size()), base.quiet || dirs.size() < 2);
  std::atomic<int64_t> done{0};
  std::mutex bar_mutex;
  SharedWalls walls(complex, &checkers.carving());
  tbb::parallel_for(size_t(0), dirs.size(), [&](size_t k) {
    Direction& d = dirs[k];
    Timer tf;
    FiltrationFile ff = direction_filtration(complex, base, d.angle_deg, walls.get(), nullptr,
                                             &checkers.carving(), walls.candidates());
    d.filtration_hash =
        filtration_content_sha256(complex_hash, {d.angle_deg}, base.force_bound, base.carve_cages);
    complex_write.get();  // rethrows its error
    if (!d.filtration_file.empty()) write_filtration(dir + "/" + d.filtration_file, ff);
    d.timings["filtration"] = tf.seconds();
    Timer tp;
    for (int m = 0; m < kForceModes; ++m) {
      if (!d.mode[m]) continue;
      SynthesizeOptions mo = base;
      mo.mode = ForceMode(m);
      CagesFile cf = direction_cages(complex, ff.directions[0], checkers.cages(),
                                     persistence_options(mo), d.filtration_hash);
      d.cages_hash[m] = cages_content_sha256(cf);
      write_cages(dir + "/" + d.cages_file[m], cf);
      d.cages[m] = std::move(cf.directions[0]);
    }
    d.timings["persistence"] = tp.seconds();
    const int64_t n = ++done;
    std::lock_guard<std::mutex> guard(bar_mutex);
    bar.update(n);
  });
  bar.finish();
}

// cells.json's directions: each distinct direction's files in the shared folder.
Json manifest_directions(const std::vector<Direction>& dirs) {
  Json out = Json::array();
  for (const Direction& d : dirs) {
    Json dj;
    dj["angle_deg"] = json_number(d.angle_deg);
    dj["filtration"] = d.filtration_file.empty() ? Json(nullptr) : Json(d.filtration_file);
    Json& c = dj["cages"];
    c = Json::object();
    for (int m = 0; m < kForceModes; ++m)
      if (d.mode[m]) c[force_mode_name(ForceMode(m))] = d.cages_file[m];
    out.push_back(std::move(dj));
  }
  return out;
}

// One cell: what a run of its options into a folder of its own would write (its summary.json
// and cages.csv, naming the shared stage files by their hashes). `files` gets cells.json's
// entry: each of the cell's stage file names and the shared file it is.
SynthesizeResult write_cell(const SynthesizeOptions& o, const std::vector<size_t>& index,
                            const std::vector<Direction>& dirs, const ComplexFile& complex,
                            const std::string& samples_hash, const std::string& complex_hash,
                            const std::map<std::string, double>& timings, Json& files) {
  const int m = int(o.mode);
  SynthesizeResult r;
  r.out_dir = o.out_dir;
  r.cages.parameters = persistence_parameter_text(persistence_options(o));
  r.stage_hashes["samples.h5"] = samples_hash;
  r.stage_hashes["complex.h5"] = complex_hash;
  files["samples.h5"] = "samples.h5";
  files["complex.h5"] = "complex.h5";
  for (size_t k = 0; k < index.size(); ++k) {
    const Direction& d = dirs[index[k]];
    DirectionRun run;
    run.angle_deg = d.angle_deg;
    run.filtration_file = "filtration-" + std::to_string(k) + ".h5";
    run.cages_file = "cages-" + std::to_string(k) + ".h5";
    run.filtration_content_sha256 = d.filtration_hash;
    run.cages_content_sha256 = d.cages_hash[m];
    r.stage_hashes[run.filtration_file] = d.filtration_hash;
    r.stage_hashes[run.cages_file] = d.cages_hash[m];
    if (!d.filtration_file.empty()) files[run.filtration_file] = d.filtration_file;
    files[run.cages_file] = d.cages_file[m];
    r.runs.push_back(run);
    r.cages.directions.push_back(d.cages[m]);
  }
  for (const char* stage : {"samples", "complex", "filtration", "persistence"})
    r.reused[stage] = false;
  r.timings = timings;
  r.ranking = rank_directions(r.cages.directions);
  if (std::none_of(r.cages.directions.begin(), r.cages.directions.end(),
                   [](const DirectionCages& d) { return !d.cages.empty(); })) {
    r.warnings.push_back(no_cage_warning(o, r.cages.directions));
    warn(o.quiet, o.out_dir + ": " + r.warnings.back());
  }
  r.summary_json = summary_json(o, complex, r);
  fs::create_directories(o.out_dir);
  write_text_atomically(o.out_dir + "/cages.csv", cages_csv(r));
  write_text_atomically(o.out_dir + "/summary.json", r.summary_json);  // last: the cell is done
  return r;
}

}  // namespace

CellsResult run_synthesis_cells(const SynthesizeOptions& given,
                                const std::vector<CellRun>& cell_runs) {
  if (cell_runs.empty()) throw UsageError("--cells: no cell");
  SynthesizeOptions base = resolved_options(given);
  if (base.refine != 0)
    throw UsageError(
        "--cells needs uniform sampling (--refine 0): refined samples depend on a cell's own "
        "directions, so a refined cell is a run of its own");
  if (base.out_dir.empty()) throw UsageError("--out is required");
  std::vector<SynthesizeOptions> opts = checked_cell_options(base, cell_runs);
  std::vector<std::vector<size_t>> index;
  std::vector<Direction> dirs = distinct_directions(base, opts, index);
  check_cell_folders(base, dirs, opts);
  const int parallel = int(std::min(dirs.size(), run_threads()));
  check_memory(synthesize_peak_bytes(base.samples, parallel), "--samples", base.samples, base.force,
               base.quiet);
  Timer total;
  CellsResult out;
  SynthesizeResult shared;  // the run's warnings (check_sizes)
  const Inputs in = read_inputs(base);
  resolve_scene_defaults(base, in);
  for (SynthesizeOptions& o : opts) resolve_scene_defaults(o, in);
  check_sizes(base, in, shared);
  for (const std::string& w : shared.warnings) warn(base.quiet, w);
  out.warnings = shared.warnings;
  const std::string dir = base.out_dir;
  fs::create_directories(dir);
  FolderLock lock(dir, base.lock, base.quiet, "ebcs-synthesize");

  // Sampling and triangulation, as a run with --refine 0 does them (samples_step).
  Timer t;
  SampleSet samples = sample_poses(in.part, in.gripper, sample_options(base));
  record_input_files(base, samples);
  write_samples(dir + "/samples.h5", samples);
  out.timings["sampling"] = t.seconds();
  if (auto w = kept_fewer_warning(base, samples)) out.warnings.push_back(*w);
  const std::string samples_hash = samples_content_sha256(samples);
  TriangulateStageOptions to;
  to.quiet = base.quiet;
  note(base.quiet, "triangulating " + std::to_string(samples.size()) + " samples");
  t = Timer();
  ComplexFile complex = run_triangulate_stage(samples, to);
  samples = SampleSet();
  // Written while the directions are computed; every direction file waits for it, so none
  // is published before the complex it comes from.
  std::shared_future<void> complex_write =
      std::async(std::launch::async, [&] { write_complex(dir + "/complex.h5", complex); }).share();
  out.timings["triangulation"] = t.seconds();
  const std::string complex_hash = complex_content_sha256(complex);

  t = Timer();
  compute_directions(base, complex, complex_hash, complex_write, dirs);
  complex_write.get();
  {
    double f = 0, p = 0;
    for (const Direction& d : dirs) f += d.timings.at("filtration"), p += d.timings.at("persistence");
    add_direction_timings(out.timings, f, p, t.seconds());
  }

  Json manifest;
  manifest["version"] = 1;
  manifest["stage_files"] = Json::array({"samples.h5", "complex.h5"});
  manifest["directions"] = manifest_directions(dirs);
  manifest["cells"] = Json::array();
  add_total_timings(out.timings, total.seconds());
  for (size_t i = 0; i < opts.size(); ++i) {
    Json files;
    out.cells.push_back(write_cell(opts[i], index[i], dirs, complex, samples_hash, complex_hash,
                                   out.timings, files));
    manifest["cells"].push_back({{"out", opts[i].out_dir}, {"files", std::move(files)}});
  }
  out.manifest_json = manifest.dump(2) + "\n";
  write_text_atomically(dir + "/cells.json", out.manifest_json);
  return out;
}

std::string cells_table(const CellsResult& result) {
  std::ostringstream s;
  for (const SynthesizeResult& r : result.cells) {
    const DirectionCages* top = r.ranking.empty() ? nullptr : &r.cages.directions[r.ranking[0]];
    const Cage* b = top ? best_cage(*top) : nullptr;
    s << r.out_dir << "  ";
    if (b)
      s << "best escape energy " << number_text(b->escape_energy) << " at direction "
        << number_text(top->angle_deg) << "\n";
    else
      s << "no cage\n";
  }
  return s.str();
}

}  // namespace ebcs
