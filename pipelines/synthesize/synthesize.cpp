#include "pipelines/synthesize/synthesize.h"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "common/geometry/shape_io.h"
#include "common/io/atomic_output.h"
#include "common/io/sha256.h"
#include "common/util/errors.h"
#include "common/util/timer.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"

namespace ebcs {
namespace {

std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "\"inf\"" : "\"-inf\"";
  if (std::isnan(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string str(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\', out += c;
    else if (c == '\n') out += "\\n";
    else if (uint8_t(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else out += c;
  }
  return out + "\"";
}
double deg(double rad) { return rad * 180.0 / M_PI; }

std::string cage_json(const Cage& c, const std::string& indent) {
  std::ostringstream s;
  s << "{\"x\": " << num(c.pose.x) << ", \"y\": " << num(c.pose.y)
    << ", \"theta_deg\": " << num(deg(c.pose.theta)) << ", \"escape_energy\": " << num(c.escape_energy)
    << ", \"paper_energy\": " << num(c.paper_energy) << ", \"void_tetrahedra\": " << c.void_tetrahedra
    << ", \"void_volume\": " << num(c.void_volume) << ", \"potential\": " << num(c.potential)
    << ", \"reachable\": " << (c.reachable ? "true" : "false") << "}";
  return s.str();
}

bool better(const Cage* a, const Cage* b) {  // a strictly better than b (null is worst)
  if (!a) return false;
  if (!b) return true;
  if (a->reachable != b->reachable) return a->reachable;
  return a->escape_energy > b->escape_energy;
}

// A direction's best cage is its best reachable one (cages are ranked reachable first);
// unreachable cages stay listed and marked but never make a direction "best".
const Cage* best_cage(const DirectionCages& d) {
  return d.cages.empty() || !d.cages[0].reachable ? nullptr : &d.cages[0];
}

// Files written by another ebcs version are never reused: a new version may compute other
// values from the same inputs, and nobody should need --force after an upgrade.
bool same_version(const std::string& file_version) { return file_version == EBCS_VERSION; }

template <typename F>
bool try_reuse(bool force, const std::string& path, F&& check) {
  if (force || !std::filesystem::exists(path)) return false;
  try {
    return check();
  } catch (const InputError&) {
    return false;  // an unreadable or foreign file is simply redone
  }
}

}  // namespace

std::vector<double> synthesis_angles(const SynthesizeOptions& o) {
  if (o.mode == "gravity") return {o.direction};
  if (o.mode != "push") throw std::invalid_argument("--mode must be gravity or push");
  if (!o.angles.empty()) return o.angles;
  if (o.directions < 1) throw std::invalid_argument("--directions must be at least 1");
  if (o.directions == 1) return {o.center};
  std::vector<double> a;
  for (int k = 0; k < o.directions; ++k)
    a.push_back(o.center - o.angle_limit + 2 * o.angle_limit * k / (o.directions - 1));
  return a;
}

SynthesizeResult run_synthesis(const SynthesizeOptions& o) {
  Timer total;
  SynthesizeResult res;
  const std::vector<double> angles = synthesis_angles(o);
  std::filesystem::create_directories(o.out_dir);
  const std::string dir = o.out_dir;

  // 1. Samples.
  SampleStageOptions so;
  so.part_file = o.part_file;
  so.gripper_file = o.gripper_file;
  so.rotation_center = o.rotation_center;
  so.samples = o.samples;
  so.seed = o.seed;
  so.nu = o.nu;
  so.eps = o.eps;
  so.theta_scale_factor = o.theta_scale_factor;
  so.theta_scale = o.theta_scale;
  so.depth_backend = o.depth_backend;
  so.radius_bound = o.radius_bound;
  so.quiet = o.quiet;
  // The embedded shapes' hashes identify the inputs (content and rotation centre).
  Shape part_shape = read_shape_file(o.part_file);
  PartFrame part = make_part_frame(part_shape, o.rotation_center);
  PreparedShape gripper = prepare_shape(read_shape_file(o.gripper_file));
  const std::string samples_path = dir + "/samples.h5";
  SampleSet samples;
  res.reused["samples"] = try_reuse(o.force, samples_path, [&] {
    samples = read_samples(samples_path);
    const auto& p = samples.params;
    const double ts = resolve_theta_scale(part, so);
    return same_version(samples.ebcs_version) && samples.geometry.part_sha256 == sha256_hex(part.shape.wkt) &&
           samples.geometry.gripper_sha256 == sha256_hex(gripper.wkt) && p.samples == o.samples &&
           p.seed == o.seed && p.nu == o.nu && p.eps == o.eps && p.theta_scale == ts &&
           p.depth_backend == o.depth_backend && p.radius_bound == o.radius_bound && int64_t(samples.size()) == o.samples;
  });
  if (!res.reused["samples"]) {
    Timer t;
    samples = sample_poses(part, gripper, so);
    samples.geometry.part_file_sha256 = sha256_file_hex(o.part_file);
    samples.geometry.gripper_file_sha256 = sha256_file_hex(o.gripper_file);
    write_samples(samples_path, samples);
    res.timings["sampling"] = t.seconds();
  }
  const std::string samples_hash = samples_content_sha256(samples);

  // 2. Complex.
  TriangulateStageOptions to;
  to.quiet = o.quiet;
  const std::string complex_path = dir + "/complex.h5";
  ComplexFile complex;
  res.reused["complex"] = try_reuse(o.force, complex_path, [&] {
    complex = read_complex(complex_path);
    auto want = sampling_parameter_text(samples);
    for (const auto& [k, v] : triangulation_parameter_text(to)) want["triangulation." + k] = v;
    return same_version(complex.ebcs_version) && complex.samples_content_sha256 == samples_hash &&
           complex.parameters == want;
  });
  if (!res.reused["complex"]) {
    Timer t;
    complex = run_triangulate_stage(samples, to);
    write_complex(complex_path, complex);
    res.timings["triangulation"] = t.seconds();
  }
  samples = SampleSet();  // the complex carries all later stages need
  const std::string complex_hash = complex_content_sha256(complex);
  auto checker = make_checker(complex.geometry);

  // 3 and 4. Per direction: filtration and persistence, directions in parallel. Each
  // direction holds only its own order while it runs.
  PersistenceStageOptions po;
  po.engine = o.engine;
  po.min_energy = o.min_energy;
  po.push = o.mode == "push";
  const size_t m = angles.size();
  std::vector<DirectionCages> per(m);
  std::vector<std::map<std::string, double>> times(m);
  std::vector<uint8_t> reused_f(m, 0), reused_c(m, 0);
  tbb::parallel_for(size_t(0), m, [&](size_t k) {
    const std::string fpath = dir + "/filtration-" + std::to_string(k) + ".h5";
    const std::string cpath = dir + "/cages-" + std::to_string(k) + ".h5";
    const std::string fhash = filtration_content_sha256(complex_hash, {angles[k]}, o.force_bound);
    CagesFile cages;
    CagesFile expected;
    expected.filtration_content_sha256 = fhash;
    expected.parameters = persistence_parameter_text(po);
    reused_c[k] = try_reuse(o.force, cpath, [&] {
      cages = read_cages(cpath);
      return same_version(cages.ebcs_version) && cages.filtration_content_sha256 == fhash && cages.parameters == expected.parameters &&
             cages.directions.size() == 1 && std::filesystem::exists(fpath) &&
             read_filtration_header(fpath).complex_content_sha256 == complex_hash &&
             same_version(read_filtration_header(fpath).ebcs_version);
    });
    if (reused_c[k]) {
      per[k] = std::move(cages.directions[0]);
      reused_f[k] = 1;
      return;
    }
    FiltrationFile ff;
    reused_f[k] = try_reuse(o.force, fpath, [&] {
      ff = read_filtration(fpath);
      return same_version(ff.ebcs_version) && ff.complex_content_sha256 == complex_hash && ff.directions.size() == 1 &&
             ff.directions[0].angle_deg == angles[k] && ff.directions[0].force == o.force_bound;
    });
    if (!reused_f[k]) {
      Timer t;
      FiltrationStageOptions fo;
      fo.angles_deg = {angles[k]};
      fo.force = o.force_bound;
      ff = run_filtration_stage(complex, fo);
      write_filtration(fpath, ff);
      times[k]["filtration"] = t.seconds();
    }
    Timer t;
    CagesFile out;
    out.filtration_content_sha256 = fhash;
    out.parameters = expected.parameters;
    out.threads = int64_t(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    out.directions.push_back(run_persistence_direction(complex, ff.directions[0], *checker, po, &out.timings));
    ff = FiltrationFile();
    write_cages(cpath, out);
    times[k]["persistence"] = t.seconds();
    per[k] = std::move(out.directions[0]);
  });
  for (size_t k = 0; k < m; ++k) {
    for (const auto& [name, s] : times[k]) res.timings[name] += s;
    res.cages.directions.push_back(std::move(per[k]));
  }
  res.reused["filtration"] = std::all_of(reused_f.begin(), reused_f.end(), [](uint8_t r) { return r; });
  res.reused["persistence"] = std::all_of(reused_c.begin(), reused_c.end(), [](uint8_t r) { return r; });
  res.cages.parameters = persistence_parameter_text(po);

  // Ranking: directions by their best (reachable first) cage, then by angle order.
  res.ranking.resize(m);
  for (size_t k = 0; k < m; ++k) res.ranking[k] = k;
  std::stable_sort(res.ranking.begin(), res.ranking.end(), [&](size_t a, size_t b) {
    return better(best_cage(res.cages.directions[a]), best_cage(res.cages.directions[b]));
  });
  res.timings["total"] = total.seconds();

  // summary.json and cages.csv.
  std::ostringstream js;
  const EmbeddedGeometry& g = complex.geometry;
  js << "{\n  \"tool\": \"ebcs-synthesize\",\n  \"version\": " << str(EBCS_VERSION) << ",\n";
  js << "  \"parameters\": {\n"
     << "    \"part\": " << str(o.part_file) << ",\n    \"gripper\": " << str(o.gripper_file) << ",\n"
     << "    \"part_file_sha256\": " << str(g.part_file_sha256) << ",\n"
     << "    \"gripper_file_sha256\": " << str(g.gripper_file_sha256) << ",\n"
     << "    \"part_sha256\": " << str(g.part_sha256) << ",\n"
     << "    \"gripper_sha256\": " << str(g.gripper_sha256) << ",\n"
     << "    \"rotation_center\": [" << num(g.rotation_center.x) << ", " << num(g.rotation_center.y) << "],\n"
     << "    \"rho\": " << num(g.rho) << ",\n"
     << "    \"samples\": " << o.samples << ",\n    \"seed\": " << o.seed << ",\n"
     << "    \"theta_scale\": " << num(complex.complex.theta_scale) << ",\n"
     << "    \"theta_scale_factor\": " << num(o.theta_scale_factor) << ",\n"
     << "    \"nu\": " << num(o.nu) << ",\n    \"eps\": " << num(o.eps) << ",\n"
     << "    \"u_t\": " << num(o.min_energy) << ",\n"
     << "    \"mode\": " << str(o.mode) << ",\n    \"force_bound\": " << num(o.force_bound) << ",\n"
     << "    \"engine\": " << str(o.engine) << ",\n    \"depth_backend\": " << str(o.depth_backend)
     << ",\n    \"radius_bound\": " << str(o.radius_bound) << "\n  },\n";
  js << "  \"complex\": {\"vertices\": " << complex.complex.num_vertices()
     << ", \"edges\": " << complex.complex.num_edges() << ", \"triangles\": " << complex.complex.num_triangles()
     << ", \"tetrahedra\": " << complex.complex.num_tetrahedra()
     << ", \"euler_characteristic\": " << complex.euler_whole
     << ", \"hidden_samples\": " << complex.hidden_samples << ", \"hidden_fraction\": "
     << num(o.samples > 0 ? double(complex.hidden_samples) / double(o.samples) : 0.0) << "},\n";
  js << "  \"directions\": [";
  for (size_t r = 0; r < m; ++r) {
    const DirectionCages& d = res.cages.directions[res.ranking[r]];
    js << (r ? "," : "") << "\n    {\"angle_deg\": " << num(d.angle_deg) << ", \"rank\": " << r + 1
       << ", \"best\": " << (best_cage(d) ? cage_json(*best_cage(d), "") : "null") << ", \"cages\": [";
    for (size_t i = 0; i < d.cages.size(); ++i)
      js << (i ? "," : "") << "\n      " << cage_json(d.cages[i], "");
    js << (d.cages.empty() ? "" : "\n    ") << "]}";
  }
  js << "\n  ],\n";
  const DirectionCages& top = res.cages.directions[res.ranking[0]];
  if (!best_cage(top)) {
    js << "  \"best\": null,\n";
  } else {
    std::string c = cage_json(*best_cage(top), "");
    js << "  \"best\": {\"angle_deg\": " << num(top.angle_deg) << ", " << c.substr(1) << ",\n";
  }
  js << "  \"reused\": {";
  bool first = true;
  for (const auto& [k, v] : res.reused) js << (first ? "" : ", ") << str(k) << ": " << (v ? "true" : "false"), first = false;
  js << "},\n  \"timings_s\": {";
  first = true;
  for (const auto& [k, v] : res.timings) js << (first ? "" : ", ") << str(k) << ": " << num(v), first = false;
  js << "}\n}\n";
  res.summary_json = js.str();
  write_text_atomically(dir + "/summary.json", res.summary_json);

  std::ostringstream csv;
  csv << "direction_rank,angle_deg,cage_rank,x,y,theta_deg,escape_energy,paper_energy,"
         "void_tetrahedra,void_volume,potential,reachable\n";
  auto csvnum = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return std::string(buf);
  };
  for (size_t r = 0; r < m; ++r) {
    const DirectionCages& d = res.cages.directions[res.ranking[r]];
    for (size_t i = 0; i < d.cages.size(); ++i) {
      const Cage& c = d.cages[i];
      csv << r + 1 << "," << csvnum(d.angle_deg) << "," << i + 1 << "," << csvnum(c.pose.x) << ","
          << csvnum(c.pose.y) << "," << csvnum(deg(c.pose.theta)) << "," << csvnum(c.escape_energy)
          << "," << csvnum(c.paper_energy) << "," << c.void_tetrahedra << "," << csvnum(c.void_volume)
          << "," << csvnum(c.potential) << "," << (c.reachable ? 1 : 0) << "\n";
    }
  }
  write_text_atomically(dir + "/cages.csv", csv.str());
  return res;
}

std::string cage_table(const SynthesizeResult& res, int top) {
  std::ostringstream s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%-5s %9s %5s %10s %10s %10s %14s %14s %9s %s\n", "rank", "angle", "cage",
                "x", "y", "theta_deg", "escape_energy", "paper_energy", "void_tets", "reachable");
  s << buf;
  for (size_t r = 0; r < res.ranking.size(); ++r) {
    const DirectionCages& d = res.cages.directions[res.ranking[r]];
    if (d.cages.empty()) {
      std::snprintf(buf, sizeof buf, "%-5zu %9.3f %5s  (no cage above u_t)\n", r + 1, d.angle_deg, "-");
      s << buf;
      continue;
    }
    for (size_t i = 0; i < d.cages.size() && int(i) < top; ++i) {
      const Cage& c = d.cages[i];
      std::snprintf(buf, sizeof buf, "%-5zu %9.3f %5zu %10.4f %10.4f %10.3f %14.6g %14.6g %9lld %s\n", r + 1,
                    d.angle_deg, i + 1, c.pose.x, c.pose.y, deg(c.pose.theta), c.escape_energy,
                    c.paper_energy, (long long)c.void_tetrahedra, c.reachable ? "yes" : "no");
      s << buf;
    }
  }
  return s.str();
}

}  // namespace ebcs
