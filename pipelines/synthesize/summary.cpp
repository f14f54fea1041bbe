#include "pipelines/synthesize/summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "common/cages/cage_fields.h"
#include "common/cages/ranking.h"
#include "common/util/errors.h"
#include "common/util/json_number.h"

namespace ebcs {
namespace {


// The reported fields of the cage table, in its order (common/cages/cage_fields.h).
Json cage_json(const Cage& c) {
  Json j = Json::object();
  report_fields(cage_fields(), c, JsonSink{j});
  return j;
}

// summary.json "parameters": what the run was asked and what it resolved.
Json parameters_json(const SynthesizeOptions& o, const ComplexFile& complex) {
  const EmbeddedGeometry& g = complex.geometry;
  Json p;
  p["part"] = o.part_file;
  p["gripper"] = o.gripper_file;
  p["part_file_sha256"] = g.part_file_sha256;
  p["gripper_file_sha256"] = g.gripper_file_sha256;
  p["part_sha256"] = g.part_sha256;
  p["gripper_sha256"] = g.gripper_sha256;
  p["rotation_center"] =
      Json::array({json_number(g.rotation_center.x), json_number(g.rotation_center.y)});
  p["rho"] = json_number(g.rho);
  p["samples"] = o.samples;
  p["seed"] = o.seed;
  p["theta_scale"] = json_number(complex.complex.theta_scale);
  p["theta_scale_factor"] = json_number(o.theta_scale_factor);
  p["nu"] = json_number(o.nu);
  // The eps the samples used (the relative default resolved), as samples.h5 records it.
  const auto eps_text = complex.parameters.find("eps");
  p["eps"] = json_number(eps_text != complex.parameters.end()
                             ? std::strtod(eps_text->second.c_str(), nullptr)
                             : o.eps);
  p["u_t"] = json_number(o.min_energy);
  // Which of these defaults were taken relative to the scene, and by which rule (a scene
  // scaled by k gets k times each): absent when every one was given.
  if (!o.relative_defaults.empty()) {
    Json& rel = p["relative_defaults"];
    rel = Json::object();
    for (const auto& [name, rule] : o.relative_defaults) rel[name] = rule;
  }
  p["mode"] = force_mode_name(o.mode);
  p["force_bound"] = json_number(o.force_bound);
  p["refine"] = o.refine;
  p["carve_cages"] = o.carve_cages;
  p["engine"] = persistence_engine_name(o.engine);
  p["depth_backend"] = o.depth_backend;
  p["radius_bound"] = o.radius_bound;
  return p;
}

Json complex_json(const SynthesizeOptions& o, const ComplexFile& complex) {
  Json c;
  const std::array<int64_t, 4> rows = complex_rows(complex);
  c["vertices"] = rows[0];
  c["edges"] = rows[1];
  c["triangles"] = rows[2];
  c["tetrahedra"] = rows[3];
  c["euler_characteristic"] = complex.euler_whole;
  c["hidden_samples"] = complex.hidden_samples;
  c["hidden_fraction"] =
      json_number(o.samples > 0 ? double(complex.hidden_samples) / double(o.samples) : 0.0);
  return c;
}

// The ranked directions, each with its best cage, its files and its cages.
Json directions_json(const SynthesizeResult& res) {
  Json out = Json::array();
  for (size_t r = 0; r < res.ranking.size(); ++r) {
    const size_t k = res.ranking[r];
    const DirectionCages& d = res.cages.directions[k];
    Json dj;
    dj["angle_deg"] = json_number(d.angle_deg);
    dj["rank"] = r + 1;
    dj["best"] = best_cage(d) ? cage_json(*best_cage(d)) : Json(nullptr);
    dj["files"] = {{"filtration", res.runs[k].filtration_file}, {"cages", res.runs[k].cages_file}};
    dj["cages"] = Json::array();
    for (const Cage& cage : d.cages) dj["cages"].push_back(cage_json(cage));
    out.push_back(std::move(dj));
  }
  return out;
}

// "refinement": what the adaptive rounds did. best_energy has one value per round measured
// before that round's samples, then the final.
Json refinement_json(const SynthesizeOptions& o, const SynthesizeResult& res) {
  const RefinementRecord& r = res.refinement;
  Json j;
  j["rounds"] = o.refine;
  j["first_fraction"] = json_number(o.refine_first_fraction);
  j["samples_per_round"] = r.samples_per_round;
  j["attempts_per_round"] = r.attempts_per_round;
  j["targets_per_round"] = r.targets_per_round;
  j["best_energy"] = Json::array();
  for (double e : r.best_energy_per_round) j["best_energy"].push_back(json_number(e));
  const DirectionCages* top = res.ranking.empty() ? nullptr : &res.cages.directions[res.ranking[0]];
  const Cage* b = top ? best_cage(*top) : nullptr;
  j["best_energy"].push_back(b ? json_number(b->escape_energy) : Json(nullptr));
  return j;
}

}  // namespace

std::string summary_json(const SynthesizeOptions& o, const ComplexFile& complex,
                         const SynthesizeResult& res) {
  Json s;
  s["tool"] = "ebcs-synthesize";
  s["version"] = EBCS_VERSION;
  s["parameters"] = parameters_json(o, complex);
  s["complex"] = complex_json(o, complex);
  s["directions"] = directions_json(res);
  const DirectionCages* top = res.ranking.empty() ? nullptr : &res.cages.directions[res.ranking[0]];
  if (top && best_cage(*top)) {
    Json b;
    b["angle_deg"] = json_number(top->angle_deg);
    const Json best = cage_json(*best_cage(*top));  // named: items() must not outlive it
    for (const auto& [k, v] : best.items()) b[k] = v;
    s["best"] = b;
  } else {
    s["best"] = nullptr;
  }
  // "reused": per stage, true when its file was reused (for every direction). With several
  // directions, "directions" says it per direction, in angle order.
  Json& u = s["reused"];
  for (const auto& [k, v] : res.reused) u[k] = v;
  if (res.runs.size() > 1) {
    u["directions"] = Json::array();
    for (const DirectionRun& run : res.runs)
      u["directions"].push_back({{"angle_deg", json_number(run.angle_deg)},
                                 {"filtration", run.filtration_reused},
                                 {"persistence", run.persistence_reused}});
  }
  // "stage_files": the content hash each stage file this summary was made from records in
  // its provenance (content_sha256 in samples.h5, complex_content_sha256 in complex.h5, ...),
  // so a reader can check that the files beside it are those files.
  Json& sf = s["stage_files"];
  sf = Json::object();
  for (const auto& [name, hash] : res.stage_hashes) sf[name] = {{"content_sha256", hash}};
  // "refinement": absent for uniform sampling and reused samples.
  if (o.refine > 0 && !res.refinement.samples_per_round.empty())
    s["refinement"] = refinement_json(o, res);
  Json& t = s["timings_s"];
  for (const auto& [k, v] : res.timings) t[k] = json_number(v);
  return s.dump(2) + "\n";
}

std::string cages_csv(const SynthesizeResult& res) {
  std::string csv = "direction_rank,angle_deg,cage_rank";
  for (const std::string& name : report_column_names<Cage>(cage_fields())) csv += "," + name;
  csv += "\n";
  for (size_t r = 0; r < res.ranking.size(); ++r) {
    const DirectionCages& d = res.cages.directions[res.ranking[r]];
    for (size_t i = 0; i < d.cages.size(); ++i) {
      csv += std::to_string(r + 1) + "," + number_text(d.angle_deg) + "," + std::to_string(i + 1);
      report_fields(cage_fields(), d.cages[i], CsvSink{csv});
      csv += "\n";
    }
  }
  return csv;
}

std::string no_cage_warning(const SynthesizeOptions& o,
                            const std::vector<DirectionCages>& directions) {
  int64_t pruned = 0, voids = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (const DirectionCages& d : directions) {
    voids += int64_t(d.pairs.size());
    pruned += d.pruned_cages;
    best = std::max(best, d.best_pruned_energy);
  }
  const auto rule = o.relative_defaults.find("u_t");
  const std::string u_t =
      "u_t = " + format_number(o.min_energy) +
      (rule != o.relative_defaults.end() ? " (the default, " + rule->second + ")"
                                         : " (--min-energy)");
  std::string w = "no cage found with escape energy >= " + u_t + " in any direction; ";
  // What happened decides the hint: weaker cages exist (then the threshold is the reason, not
  // the sample count), or voids closed without a free pose, or no void closed at all.
  // The best pruned energy printed with the fewest digits (from 6) that do not exceed it, so
  // that giving it as --min-energy keeps that cage.
  auto rounded_down = [](double v) {
    std::string t = format_number(v);
    for (int digits = 6; std::strtod(t.c_str(), nullptr) > v && digits < 18; ++digits) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.*g", digits, v);
      t = buf;
    }
    return t;
  };
  if (pruned > 0)
    return w + std::to_string(pruned) + " weaker cage(s) were pruned, the best with escape energy " +
           rounded_down(best) + ": --min-energy " + rounded_down(best) +
           " (or lower) lists them";
  if (voids > 0)
    return w + std::to_string(voids) +
           " void(s) closed, but none is a cage (no collision-free pose the exact test accepts, "
           "or one that escapes at no cost); more samples (--samples, now " +
           std::to_string(o.samples) + ") resolve them";
  return w + "no void of free space closed; more samples (--samples, now " +
         std::to_string(o.samples) + ") resolve narrower passages";
}

std::string cage_table(const SynthesizeResult& res, int top) {
  std::ostringstream s;
  char buf[256];
  // Lengths and energies with significant digits (%g), not fixed decimals: a part in metres
  // prints its poses as well as one in millimetres.
  std::snprintf(buf, sizeof buf, "%-5s %9s %5s", "rank", "angle", "cage");
  std::string header = buf;
  report_fields(cage_fields(), Cage{}, TableSink{header, true});
  s << header << "\n";
  for (size_t r = 0; r < res.ranking.size(); ++r) {
    const DirectionCages& d = res.cages.directions[res.ranking[r]];
    if (d.cages.empty()) {
      std::snprintf(buf, sizeof buf, "%-5zu %9.3f %5s  (no cage above u_t)\n", r + 1, d.angle_deg,
                    "-");
      s << buf;
      continue;
    }
    for (size_t i = 0; i < d.cages.size() && int(i) < top; ++i) {
      std::snprintf(buf, sizeof buf, "%-5zu %9.3f %5zu", r + 1, d.angle_deg, i + 1);
      std::string row = buf;
      report_fields(cage_fields(), d.cages[i], TableSink{row});
      s << row << "\n";
    }
  }
  return s.str();
}

}  // namespace ebcs
