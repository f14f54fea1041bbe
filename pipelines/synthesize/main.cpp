// ebcs-synthesize: sample, triangulate once, and find ranked cages for one or more directions.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/util/cli.h"
#include "common/util/progress.h"
#include "pipelines/synthesize/cells.h"
#include "pipelines/synthesize/synthesize.h"
#include "common/util/json_number.h"
#include "common/util/errors.h"
#include "pipelines/verify/verify.h"
#include "stages/sample/sampling_options.h"

extern char** environ;

namespace {

// --render: ebcs-render (pipelines/render, Python) from the folder of this executable, on the
// run folder just written. Spawned without a shell, so no argument is ever re-parsed.
void render_run(const std::string& out_dir, int top, bool quiet) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string tool = (self.parent_path() / "ebcs-render").string();
  if (ec || !std::filesystem::exists(tool))
    throw std::runtime_error("--render: ebcs-render not found beside ebcs-synthesize (" + tool +
                             ")");
  std::vector<std::string> args = {tool, out_dir, "--top", std::to_string(top)};
  if (quiet) args.push_back("--quiet");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("--render: cannot start " + tool);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {}
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("--render: ebcs-render failed on " + out_dir);
}

// The options that say a run's directions: the command line's, and each cell's of --cells
// (parsed by the same definitions, so a cell means what the same flags mean on a run).
struct DirectionOptions {
  CLI::Option *mode, *direction, *directions, *angle_limit, *center, *angles;
  // Which were given (on the command line or in a config file): validate_options refuses the
  // ones that do not fit the mode, before anything is read or written.
  void record_given(ebcs::SynthesizeOptions& o) const {
    o.given.direction = direction->count() > 0;
    o.given.directions = directions->count() > 0;
    o.given.angle_limit = angle_limit->count() > 0;
    o.given.center = center->count() > 0;
  }
  bool any_given() const {
    for (const CLI::Option* opt : {mode, direction, directions, angle_limit, center, angles})
      if (opt->count() > 0) return true;
    return false;
  }
};

DirectionOptions add_direction_options(CLI::App& app, ebcs::SynthesizeOptions& o) {
  using ebcs::number_option;
  using ebcs::NumberRange;
  DirectionOptions d;
  // Parsed once, here (common/persistence/force_mode.h); inside, only the enum is compared.
  d.mode = app.add_option_function<std::string>(
                  "--mode", [&o](const std::string& name) { o.mode = ebcs::parse_force_mode(name); },
                  "gravity (one direction) or push (several, with reachability)")
               ->default_str(ebcs::force_mode_name(o.mode))
               ->check(CLI::IsMember(ebcs::force_mode_names()));
  d.direction =
      number_option(app.add_option("--direction", o.direction,
                                   "Gravity: uphill direction, degrees from +x (90: down)")
                        ->capture_default_str(),
                    NumberRange::any());
  d.directions =
      number_option(app.add_option("--directions", o.directions, "Push: number M of directions")
                        ->capture_default_str(),
                    NumberRange::at_least(1).integer());
  d.angle_limit =
      number_option(app.add_option("--angle-limit", o.angle_limit,
                                   "Push: directions span center +- limit (degrees, in [0, 180))")
                        ->capture_default_str(),
                    NumberRange::between(0, 180, true, false));
  d.center =
      number_option(app.add_option("--center", o.center, "Push: centre direction (degrees)")
                        ->capture_default_str(),
                    NumberRange::any());
  d.angles = number_option(app.add_option("--angles", o.angles,
                               "Push: explicit directions, e.g. 60,90,120 (instead of "
                               "--directions/--angle-limit/--center)")
                    ->delimiter(','),
                NumberRange::any());
  return d;
}

// --cells FILE: JSON {"cells": [{"out": DIR, "args": ["--mode", "push", "--angles", "60,90"]},
// ...]} (docs/cli.md). Each cell's args are direction options only; its folder is relative
// to the current one.
std::vector<ebcs::CellRun> read_cells_file(const std::string& path,
                                           const ebcs::SynthesizeOptions& base) {
  std::ifstream in(path);
  if (!in) throw ebcs::InputError(path + ": cannot read the --cells file");
  ebcs::Json doc;
  try {
    doc = ebcs::Json::parse(in);
  } catch (const std::exception& e) {
    throw ebcs::InputError(path + ": not valid JSON (--cells): " + e.what());
  }
  if (!doc.is_object() || !doc.contains("cells") || !doc["cells"].is_array())
    throw ebcs::InputError(path + ": --cells file must be {\"cells\": [{\"out\": DIR, "
                           "\"args\": [...]}, ...]}");
  std::vector<ebcs::CellRun> cells;
  size_t i = 0;
  for (const ebcs::Json& c : doc["cells"]) {
    const std::string where = path + ": cell " + std::to_string(++i);
    if (!c.is_object() || !c.contains("out") || !c["out"].is_string() || c["out"].get<std::string>().empty())
      throw ebcs::InputError(where + ": needs \"out\", the cell's folder");
    std::vector<std::string> args;
    if (c.contains("args")) {
      if (!c["args"].is_array()) throw ebcs::InputError(where + ": \"args\" must be a list");
      for (const ebcs::Json& a : c["args"]) {
        if (!a.is_string()) throw ebcs::InputError(where + ": \"args\" must be strings");
        args.push_back(a.get<std::string>());
      }
    }
    ebcs::CellRun cell;
    cell.out_dir = c["out"].get<std::string>();
    cell.options = base;
    CLI::App parser{"a cell of --cells", "cell"};
    const DirectionOptions d = add_direction_options(parser, cell.options);
    std::reverse(args.begin(), args.end());  // CLI11 parses a vector from its back
    try {
      parser.parse(args);
    } catch (const CLI::ParseError& e) {
      throw ebcs::UsageError(where + ": " + e.what());
    }
    d.record_given(cell.options);
    cells.push_back(std::move(cell));
  }
  return cells;
}

// The run's options: inputs, output, sampling, refinement, directions, the field, carving and
// persistence (into `o`; "x,y" of --rotation-center into `rotation_center`).
DirectionOptions add_run_options(CLI::App& app, ebcs::SynthesizeOptions& o,
                                 std::vector<double>& rotation_center) {
  // Paths from a --config file are relative to its folder (ebcs::path_option).
  ebcs::path_option(app, app.add_option("--part,-p", o.part_file,
                                        "Part: WKT polygon/multipolygon or OBJ/OFF/STL mesh"))
      ->required();
  ebcs::path_option(
      app, app.add_option("--gripper,-g", o.gripper_file, "Gripper: WKT polygon/multipolygon"))
      ->required();
  ebcs::path_option(app, app.add_option("--out,-o", o.out_dir,
                                        "Output folder (stage files, summary.json, cages.csv)"))
      ->required();
  using ebcs::number_option;
  using ebcs::NumberRange;
  // The sampling options, as ebcs-sample has them (stages/sample/sampling_options.h).
  ebcs::add_sampling_options(app, ebcs::sampling_flags(o, rotation_center));
  number_option(app.add_option("--refine", o.refine,
                               "Adaptive refinement rounds after a uniform pass: the first near "
                               "thin walls of the collision space (and, under " +
                                   std::to_string(ebcs::kBoundaryShareBelow) +
                                   " --samples, toward its boundary), the others toward the "
                                   "cages' passages (0: uniform; default 1)"),
                NumberRange::between(0, 64).integer());
  number_option(app.add_option("--refine-first-fraction", o.refine_first_fraction,
                               "With --refine: share of --samples in the uniform pass (default "
                               "0.6 under " + std::to_string(ebcs::kLargerFirstPassFrom) +
                                   " --samples, else 0.8)"),
                NumberRange::between(0, 1, false, true));
  number_option(app.add_option("--time-budget", o.time_budget,
                               "With --refine: seconds for the rounds (0: no limit)")
                    ->capture_default_str(),
                NumberRange::at_least(0));
  DirectionOptions directions = add_direction_options(app, o);
  number_option(app.add_option("--force-bound,-F", o.force_bound, "Force bound F of P = F d.(x, y)")
                    ->capture_default_str(),
                NumberRange::above(0));
  number_option(app.add_option("--carve-cages", o.carve_cages,
                               "Cages per direction whose escape passages get certified balls "
                               "of their own and certified walls (escape carving; 0: none)")
                    ->capture_default_str(),
                NumberRange::between(0, 1000).integer());
  number_option(
      app.add_option("--min-energy", o.min_energy, ebcs::kMinEnergyHelp),
      NumberRange::at_least(0));
  app.add_option_function<std::string>(
         "--engine", [&o](const std::string& name) { o.engine = ebcs::parse_persistence_engine(name); },
         "H2 engine: union-find or phat")
      ->default_str(ebcs::kDefaultPersistenceEngine)
      ->check(CLI::IsMember(ebcs::persistence_engine_names()));
  number_option(app.add_option("--top", o.top, "Cages per direction in the printed table")
                    ->capture_default_str(),
                NumberRange::at_least(0).integer());
  app.add_flag("--force", o.force,
               "Redo every stage even if its file matches, and run even if the memory estimate "
               "for --samples exceeds the available memory");
  return directions;
}

// How the run treats its folder (what is written, a second writer) and what follows the run.
struct FolderAndAfter {
  bool no_filtration_files = false;
  std::string lock_mode = "wait";
  bool verify = false;
  ebcs::VerifyOptions vo;
  CLI::Option *verify_planner = nullptr, *verify_time = nullptr, *verify_cages = nullptr;
  bool render = false;
  int render_top = 3;
  CLI::Option* render_top_option = nullptr;
  std::string cells_file;

  void add(CLI::App& app) {
    using ebcs::number_option;
    using ebcs::NumberRange;
    app.add_flag("--no-filtration-files", no_filtration_files,
                 "Write no filtration-k.h5 for the directions computed (cages are enough for a "
                 "rerun to reuse a direction); an earlier one for such a direction is removed");
    app.add_option("--lock", lock_mode,
                   "When another run is writing --out: wait for it, or fail naming its pid")
        ->capture_default_str()
        ->check(CLI::IsMember({"wait", "fail"}));
    app.add_flag("--verify", verify,
                 "Prove an upper bound per cage by a checked escape path (ebcs-verify) afterwards; "
                 "exit 4 if one breaks a lower bound");
    verify_planner =
        app.add_option("--verify-planner", vo.planner, "With --verify: the planner")
            ->capture_default_str()
            ->check(CLI::IsMember(ebcs::verify_planner_names()));
    verify_time = number_option(
        app.add_option("--verify-time-limit", vo.time_limit, "With --verify: seconds per cage")
            ->capture_default_str(),
        NumberRange::above(0));
    verify_cages =
        number_option(app.add_option("--verify-cages", vo.cages,
                                     "With --verify: the first N cages of each direction (0: all)")
                          ->capture_default_str(),
                      NumberRange::at_least(0).integer());
    app.add_flag("--render", render, "Draw the cages and write report.html (ebcs-render) afterwards");
    render_top_option =
        number_option(app.add_option("--render-top", render_top,
                                     "With --render: cages drawn per direction (-1: all)")
                          ->capture_default_str(),
                      NumberRange::at_least(-1).integer());
    ebcs::path_option(
        app, app.add_option("--cells", cells_file,
                            "Several direction sets from one complex: a JSON file of cells "
                            "{\"cells\": [{\"out\": DIR, \"args\": [direction options]}]}, each "
                            "written as its own summary.json and cages.csv (uniform sampling; "
                            "--out holds the shared stage files and cells.json)"));
  }

  // The combinations that make no sense, refused before anything is read or written.
  void check() const {
    if (no_filtration_files && render)
      throw ebcs::UsageError(
          "--no-filtration-files cannot go with --render: the pictures of a cage's void read "
          "its direction's filtration file");
    if (render_top_option->count() > 0 && !render)
      throw ebcs::UsageError("--render-top needs --render (it says how many cages to draw)");
    for (const CLI::Option* opt : {verify_planner, verify_time, verify_cages})
      if (opt->count() > 0 && !verify) throw ebcs::UsageError(opt->get_name() + " needs --verify");
  }
};

// --verify and --render on the run folder just written; true if a bound broke (exit 4).
bool after_run(const ebcs::SynthesizeOptions& o, FolderAndAfter& f, bool quiet) {
  bool broken = false;
  if (f.verify) {
    f.vo.run_dir = o.out_dir;
    f.vo.quiet = quiet;
    ebcs::VerifyResult v = ebcs::run_verify(f.vo);
    ebcs::merge_verify_into_run(o.out_dir, v);
    std::cout << ebcs::verify_table(v);
    for (const std::string& m : v.broken) std::cerr << "ebcs-synthesize: " << m << "\n";
    broken = !v.broken.empty();
  }
  if (f.render) render_run(o.out_dir, f.render_top, quiet);
  return broken;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Synthesize energy-bounded caging grasps of a planar part", "ebcs-synthesize"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  // Which options are lengths and which defaults follow the scene (issue 31): a part in
  // metres and one in millimetres get the same cages, k times the energies.
  app.footer(app.get_footer() +
             "\nUnits: lengths (--eps, --theta-scale, --rotation-center, the shapes) are in the "
             "input files' units; energies (--min-energy, escape energies) are force x length. "
             "Left out, --eps, --theta-scale and --min-energy are relative to the scene (rho, "
             "the pose box), recorded in summary.json (parameters.relative_defaults).");
  ebcs::SynthesizeOptions o;
  std::vector<double> rotation_center;
  const DirectionOptions direction_options = add_run_options(app, o, rotation_center);
  FolderAndAfter f;
  f.add(app);
  bool broken = false;
  const int rc = ebcs::run_cli(app, common, argc, argv, [&] {
    f.check();
    o.quiet = common.quiet;
    o.lock = ebcs::parse_lock_mode(f.lock_mode);
    o.filtration_files = !f.no_filtration_files;
    o.keep_lock = true;  // held through --verify and --render, released at exit
    if (rotation_center.size() == 2)
      o.rotation_center = ebcs::Vec2{rotation_center[0], rotation_center[1]};
    // Given on the command line or in the config file: validate_options refuses the ones
    // that do not fit the mode, before anything is read or written.
    direction_options.record_given(o);
    if (!f.cells_file.empty()) {
      if (direction_options.any_given())
        throw ebcs::UsageError(
            "--cells gives each cell its directions; --mode, --direction, --directions, "
            "--angle-limit, --center and --angles cannot be given with it");
      if (f.verify || f.render)
        throw ebcs::UsageError("--verify and --render work on one run folder, not with --cells");
      const ebcs::CellsResult r = ebcs::run_synthesis_cells(o, read_cells_file(f.cells_file, o));
      std::cout << ebcs::cells_table(r);
      return;
    }
    ebcs::SynthesizeResult r = ebcs::run_synthesis(o);
    std::cout << ebcs::cage_table(r, o.top);  // the results: on stdout, --quiet or not
    ebcs::note(common.quiet, "results in " + o.out_dir + "/summary.json and cages.csv");
    broken = after_run(o, f, common.quiet);
  });
  // A checked escape path below a printed lower bound: exit 4 (docs/formats.md, ebcs-verify).
  if (rc == 0 && broken) return ebcs::kExitBrokenBound;
  return rc;
}
