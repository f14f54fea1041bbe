#include "pipelines/verify/verify.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/collision/collision_checker.h"
#include "common/collision/scene_checker.h"
#include "common/geometry/shape_io.h"
#include "common/io/atomic_output.h"
#include "common/io/cages_file.h"
#include "common/io/samples_file.h"
#include "common/util/errors.h"
#include "common/util/input_file.h"
#include "common/util/json_number.h"
#include "common/util/progress.h"
#include "common/util/text.h"
#include "common/util/timer.h"
#include "common/verify/checked_motion.h"
#include "common/verify/verified_cage_fields.h"
#include "common/verify/lattice_planner.h"
#include "pipelines/verify/ompl_planner.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

struct RunDirection {
  double angle_deg = 90;
  std::string cages_file;
  DirectionCages cages;
};

// summary.json's directions (ranked best first) with their cages files.
std::vector<RunDirection> read_run(const std::string& dir) {
  const std::string path = dir + "/summary.json";
  if (!fs::exists(path))
    throw InputError(
        path + ": cannot open: No such file or directory (not an ebcs-synthesize run folder?)");
  const std::string text = read_input_file(path, "summary.json file");
  Json s;
  try {
    s = Json::parse(text);
  } catch (const std::exception& e) {
    throw InputError(path + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!s.contains("directions") || !s["directions"].is_array())
    throw InputError(path + ": missing 'directions' (not an ebcs-synthesize summary)");
  std::vector<RunDirection> out;
  for (const Json& d : s["directions"]) {
    RunDirection r;
    if (!d.contains("files") || !d["files"].contains("cages") || !d["files"]["cages"].is_string())
      throw InputError(path + ": a direction without files.cages");
    r.cages_file = d["files"]["cages"].get<std::string>();
    CagesFile cf = read_cages(dir + "/" + r.cages_file);
    if (cf.directions.size() != 1)
      throw InputError(dir + "/" + r.cages_file + ": expected one direction, found " +
                       std::to_string(cf.directions.size()));
    r.cages = std::move(cf.directions[0]);
    r.angle_deg = r.cages.angle_deg;
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace

std::vector<std::string> verify_planner_names() {
  std::vector<std::string> v{"lattice"};
  for (const std::string& p : ompl_planner_names()) v.push_back(p);
  return v;
}

namespace {

// The scene a run folder's cages are verified in: its directions and cages, the exact
// checker of its embedded shapes, and the motion checks' settings.
struct VerifyScene {
  std::vector<RunDirection> run;
  std::unique_ptr<CollisionChecker> checker;
  double theta_scale = 0;
  BBox box;
  double box_size = 0;  // the pose box's larger side: the broken-bound rule's scale
  MotionOptions motion;
};

void check_verify_options(const VerifyOptions& o) {
  bool known = false;
  std::string list;
  for (const std::string& p : verify_planner_names()) {
    known |= p == o.planner;
    list += (list.empty() ? "" : ", ") + p;
  }
  if (!known) throw UsageError("--planner must be one of " + list + ", got '" + o.planner + "'");
  check_number("--time-limit", o.time_limit, NumberRange::above(0));
  check_number("--cages", double(o.cages), NumberRange::at_least(0).integer());
  if (!fs::is_directory(o.run_dir)) throw InputError(o.run_dir + ": not a folder");
}

VerifyScene read_scene(const std::string& run_dir) {
  VerifyScene sc;
  sc.run = read_run(run_dir);
  const SampleSet samples = read_samples(run_dir + "/samples.h5");
  sc.checker = make_scene_checker(samples.geometry);
  sc.theta_scale = samples.params.theta_scale;
  sc.box = samples.box;
  sc.box_size = std::max(sc.box.xmax - sc.box.xmin, sc.box.ymax - sc.box.ymin);
  sc.motion.min_step = 1e-5 * sc.box_size;
  return sc;
}

// One cage: an escape path by the planner, and what it proves (u+, and whether it breaks u-).
VerifiedCage verify_cage(const VerifyScene& sc, size_t dir, size_t index, const VerifyOptions& o,
                         uint64_t seed, const StopToken& stop) {
  const Cage& cage = sc.run[dir].cages.cages[index];
  const MotionChecker mc(*sc.checker, sc.theta_scale, sc.motion);  // per task: own statistics
  EscapeProblem pb;
  pb.start = cage.pose;
  pb.pose_box = sc.box;
  pb.angle_deg = sc.run[dir].angle_deg;
  pb.force = sc.run[dir].cages.force;
  EscapePath path;
  if (o.planner == "lattice") {
    LatticeOptions lo;
    lo.time_limit = o.time_limit;
    lo.stop = stop;
    path = plan_lattice(mc, pb, lo);
  } else {
    path = plan_ompl(mc, pb, o.planner, o.time_limit, seed, stop);
  }
  VerifiedCage vc;
  vc.cage_index = int64_t(index);
  vc.pose = cage.pose;
  vc.potential = pb.potential(cage.pose);
  vc.escape_energy = cage.escape_energy;
  vc.planner = o.planner;
  vc.seconds = path.seconds;
  vc.found = path.found;
  if (!o.quiet)
    note(false, "direction " + number_text(pb.angle_deg) + " cage " + std::to_string(index + 1) +
                    ": " + path.detail);
  if (path.found) {
    vc.path = path.poses;
    vc.escape_level_upper = path_max_potential(pb, path.poses);
    vc.escape_energy_upper = vc.escape_level_upper - vc.potential;
    vc.path_length = path_length(path.poses, sc.theta_scale);
    vc.broken = breaks_lower_bound(vc.escape_energy, vc.escape_energy_upper, vc.potential,
                                   pb.force, sc.box_size);
  } else {
    vc.escape_level_upper = vc.escape_energy_upper = INFINITY;
  }
  return vc;
}

// One message per broken bound, naming the cage and the path that proves it.
std::vector<std::string> broken_bound_messages(const VerifyFile& vf) {
  std::vector<std::string> out;
  for (size_t k = 0; k < vf.directions.size(); ++k)
    for (const VerifiedCage& c : vf.directions[k].cages)
      if (c.broken) {
        std::ostringstream m;
        m << "broken lower bound: direction " << number_text(vf.directions[k].angle_deg)
          << " deg (rank " << k + 1 << "), cage " << c.cage_index + 1 << " at x "
          << number_text(c.pose.x) << ", y " << number_text(c.pose.y) << ", theta "
          << number_text(degrees(c.pose.theta)) << " deg: u- = " << number_text(c.escape_energy)
          << " but a checked escape path (" << c.path.size() << " poses, verify.h5 directions/" << k
          << ") proves u+ = " << number_text(c.escape_energy_upper);
        out.push_back(m.str());
      }
  return out;
}

// verify.json: the same numbers without HDF5, in summary.json's direction order.
std::string verify_json(const VerifyOptions& o, const VerifyResult& res) {
  const VerifyFile& vf = res.file;
  Json j;
  j["tool"] = "ebcs-verify";
  j["version"] = EBCS_VERSION;
  j["planner"] = o.planner;
  j["time_limit_s"] = json_number(o.time_limit);
  j["tolerance"] = json_number(kBoundTolerance);
  j["directions"] = Json::array();
  for (size_t k = 0; k < vf.directions.size(); ++k) {
    const VerifiedDirection& d = vf.directions[k];
    Json dj;
    dj["angle_deg"] = json_number(d.angle_deg);
    dj["rank"] = k + 1;
    dj["cages_file"] = d.cages_file;
    dj["cages"] = Json::array();
    for (const VerifiedCage& c : d.cages) {
      // The reported fields of the verified cage table, with the rank first and the path's
      // pose count before its length (docs/formats.md).
      Json fields = Json::object();
      report_fields(verified_cage_fields(), c, JsonSink{fields});
      Json cj;
      cj["cage_rank"] = c.cage_index + 1;
      for (const auto& item : fields.items()) {
        if (item.key() == "path_length") cj["path_poses"] = c.path.size();
        cj[item.key()] = item.value();
      }
      if (!c.found) {  // no path: no upper bound, no length (the places keep their order)
        cj["escape_energy_upper"] = "none";
        cj["path_length"] = nullptr;
      }
      dj["cages"].push_back(std::move(cj));
    }
    j["directions"].push_back(std::move(dj));
  }
  j["broken"] = res.broken;
  Json& t = j["timings_s"];
  for (const auto& [k, v] : vf.timings) t[k] = json_number(v);
  return j.dump(2) + "\n";
}

}  // namespace

VerifyResult run_verify(const VerifyOptions& o) {
  Timer total;
  check_verify_options(o);
  Timer t_read;
  const VerifyScene sc = read_scene(o.run_dir);
  const double read_seconds = t_read.seconds();

  VerifyResult res;
  VerifyFile& vf = res.file;
  vf.tolerance = kBoundTolerance;
  vf.parameters = {{"planner", o.planner},
                   {"time_limit", exact_text(o.time_limit)},
                   {"cages", std::to_string(o.cages)},
                   {"seed", std::to_string(o.seed)},
                   {"fraction", exact_text(sc.motion.fraction)},
                   {"min_step", exact_text(sc.motion.min_step)},
                   {"margin", exact_text(SeparationQuery::kRelativeMargin)},
                   {"run_dir", o.run_dir}};
  // One job per cage (the first --cages of each direction), cages of all directions in parallel.
  std::vector<std::pair<size_t, size_t>> jobs;
  for (size_t k = 0; k < sc.run.size(); ++k) {
    VerifiedDirection vd;
    vd.angle_deg = sc.run[k].angle_deg;
    vd.force = sc.run[k].cages.force;
    vd.cages_file = sc.run[k].cages_file;
    const size_t all = sc.run[k].cages.cages.size();
    const size_t n = o.cages > 0 ? std::min<size_t>(size_t(o.cages), all) : all;
    vd.cages.resize(n);
    for (size_t i = 0; i < n; ++i) jobs.emplace_back(k, i);
    vf.directions.push_back(std::move(vd));
  }
  Timer t_plan;
  // A stop request (common/util/run_observer.h) ends every cage's planner, on any thread.
  const StopToken stop = current_stop();
  tbb::parallel_for(size_t(0), jobs.size(), [&](size_t j) {
    if (stop.requested()) return;
    const auto [k, i] = jobs[j];
    vf.directions[k].cages[i] = verify_cage(sc, k, i, o, o.seed + j, stop);
  });
  stop.throw_if_requested();  // a stopped run writes nothing
  res.broken = broken_bound_messages(vf);
  vf.timings = {{"read", read_seconds}, {"plan", t_plan.seconds()}, {"total", total.seconds()}};
  res.json = verify_json(o, res);
  write_verify(o.run_dir + "/verify.h5", vf);
  write_text_atomically(o.run_dir + "/verify.json", res.json);
  return res;
}

std::string verify_table(const VerifyResult& r) {
  std::ostringstream out;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%5s %9s %5s %12s %12s %8s %8s\n", "rank", "angle", "cage", "u-",
                "u+", "u+/u-", "seconds");
  out << buf;
  for (size_t k = 0; k < r.file.directions.size(); ++k) {
    const VerifiedDirection& d = r.file.directions[k];
    for (const VerifiedCage& c : d.cages) {
      const std::string upper = c.found ? number_text(c.escape_energy_upper) : "none";
      std::string ratio = "-";
      if (c.found && std::isfinite(c.escape_energy) && c.escape_energy > 0)
        ratio = number_text(c.escape_energy_upper / c.escape_energy);
      std::snprintf(buf, sizeof buf, "%5zu %9s %5lld %12s %12s %8.6s %8.2f%s\n", k + 1,
                    number_text(d.angle_deg).c_str(), (long long)c.cage_index + 1,
                    number_text(c.escape_energy).c_str(), upper.c_str(), ratio.c_str(), c.seconds,
                    c.broken ? "  BROKEN" : "");
      out << buf;
    }
  }
  return out.str();
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// (direction rank, cage rank) -> the verified cage's record in verify.json.
using VerifiedByRank = std::map<std::pair<int64_t, int64_t>, const Json*>;

// u+ as verify.json has it: a number, or "none" when no path was found.
const Json& upper_bound(const Json& verified_cage) {
  return verified_cage.at("escape_energy_upper");
}

// summary.json: u+ (and the planner and its time) per verified cage, per direction's best and
// for the run's best; a "verify" block. Earlier verify columns are replaced, never stacked.
void merge_summary(const std::string& summary_path, const Json& verified,
                   const VerifiedByRank& by_rank, const VerifyResult& result) {
  Json summary = Json::parse(slurp(summary_path), nullptr, false);
  if (summary.is_discarded() || !summary.contains("directions"))
    throw InputError(summary_path + ": not a summary.json of ebcs-synthesize");
  for (Json& d : summary["directions"]) {
    const int64_t rank = d["rank"].get<int64_t>();
    int64_t i = 0;
    for (Json& c : d["cages"]) {
      ++i;
      for (const char* k : {"escape_energy_upper", "verify_planner", "verify_seconds"}) c.erase(k);
      auto it = by_rank.find({rank, i});
      if (it == by_rank.end()) continue;
      const Json& v = *it->second;
      c["escape_energy_upper"] = upper_bound(v);
      c["verify_planner"] = v.at("planner");
      c["verify_seconds"] = v.at("seconds");
    }
    if (d["best"].is_object() && !d["cages"].empty() &&
        d["cages"][0].contains("escape_energy_upper"))
      d["best"]["escape_energy_upper"] = d["cages"][0]["escape_energy_upper"];
  }
  if (summary["best"].is_object()) {
    summary["best"].erase("escape_energy_upper");
    for (const Json& d : summary["directions"])
      if (d["rank"].get<int64_t>() == 1 && d["best"].is_object() &&
          d["best"].contains("escape_energy_upper"))
        summary["best"]["escape_energy_upper"] = d["best"]["escape_energy_upper"];
  }
  Json& vj = summary["verify"];
  vj = Json::object();
  vj["planner"] = verified["planner"];
  vj["time_limit_s"] = verified["time_limit_s"];
  vj["broken"] = result.broken.size();
  vj["file"] = "verify.h5";
  write_text_atomically(summary_path, summary.dump(2) + "\n");
}

// cages.csv: one more column, escape_energy_upper, matched by (direction_rank, cage_rank); an
// earlier run's column is replaced.
void merge_csv(const std::string& csv_path, const VerifiedByRank& by_rank) {
  std::istringstream in(slurp(csv_path));
  std::string line, out;
  bool header = true;
  const std::string column = "escape_energy_upper";
  bool had_column = false;
  while (std::getline(in, line)) {
    if (header) {
      had_column = line.size() >= column.size() &&
                   line.compare(line.size() - column.size(), column.size(), column) == 0;
      out += had_column ? line : line + "," + column;
      out += "\n";
      header = false;
      continue;
    }
    if (line.empty()) continue;
    if (had_column) line = line.substr(0, line.rfind(','));
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    std::string value;
    if (f.size() >= 3) {
      auto it = by_rank.find({std::stoll(f[0]), std::stoll(f[2])});
      if (it != by_rank.end()) {
        const Json& u = upper_bound(*it->second);
        value = u.is_string() ? u.get<std::string>() : number_text(u.get<double>());
      }
    }
    out += line + "," + value + "\n";
  }
  write_text_atomically(csv_path, out);
}

}  // namespace

void merge_verify_into_run(const std::string& run_dir, const VerifyResult& result) {
  namespace fs = std::filesystem;
  const Json verified = Json::parse(result.json);
  VerifiedByRank by_rank;
  for (const Json& d : verified["directions"])
    for (const Json& c : d["cages"])
      by_rank[{d["rank"].get<int64_t>(), c["cage_rank"].get<int64_t>()}] = &c;
  merge_summary((fs::path(run_dir) / "summary.json").string(), verified, by_rank, result);
  merge_csv((fs::path(run_dir) / "cages.csv").string(), by_rank);
}

}  // namespace ebcs
