#include "common/io/cages_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <utility>

#include "common/cages/cage_fields.h"
#include "common/io/hdf5_file.h"
#include "common/io/record_columns.h"
#include "common/io/provenance.h"
#include "common/util/sha256.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"

namespace ebcs {

std::string cages_content_sha256(const CagesFile& c) {
  std::string text = c.filtration_content_sha256;
  for (const auto& [k, v] : c.parameters) text += "\n" + k + "=" + v;
  return sha256_hex(text);
}

void write_cages(const std::string& path, const CagesFile& cf) {
  std::map<std::string, std::string> params = cf.parameters;
  params["filtration_content_sha256"] = cf.filtration_content_sha256;
  params["cages_content_sha256"] = cages_content_sha256(cf);
  write_stage_file(
      path, kCagesFormat, kCagesFormatVersion, "ebcs-persistence", cf.threads, params, cf.timings,
      [&](h5::File& f) {
        f.set_attr("num_directions", int64_t(cf.directions.size()));
        for (size_t k = 0; k < cf.directions.size(); ++k) {
          // The compact diagram: rows for the pairs with positive persistence, a count for the
          // others (extract_cages gives it so already; a hand-made DirectionCages is compacted).
          DirectionCages compacted;
          const DirectionCages* dp = &cf.directions[k];
          for (const PersistencePair& pp : dp->pairs)
            if (!(pp.birth > pp.death)) {
              compacted = *dp;
              drop_zero_persistence_pairs(compacted);
              dp = &compacted;
              break;
            }
          const DirectionCages& d = *dp;
          if (d.status.size() != d.pairs.size())
            throw std::invalid_argument("write_cages: status and pairs differ in length");
          h5::Group g = f.create_group("directions/" + std::to_string(k));
          g.set_attr("angle_deg", d.angle_deg);
          g.set_attr("force", d.force);
          std::vector<int32_t> bt, dt;
          std::vector<double> bv, dv;
          std::vector<uint8_t> st;
          for (size_t i = 0; i < d.pairs.size(); ++i) {
            bt.push_back(d.pairs[i].birth_triangle);
            dt.push_back(d.pairs[i].death_tetrahedron);
            bv.push_back(d.pairs[i].birth);
            dv.push_back(d.pairs[i].death);
            st.push_back(uint8_t(d.status[i]));
          }
          h5::Group p = g.create_group("diagram");
          p.write("birth_triangle", bt);
          p.write("death_tetrahedron", dt);
          p.write("birth", bv);
          p.write("death", dv);
          p.write("status", st);
          p.set_attr("zero_persistence_pairs", d.zero_persistence_pairs);
          p.set_attr("best_pruned_energy", d.best_pruned_energy);
          p.set_attr("pruned_cages", d.pruned_cages);
          p.set_attr("status_codes",
                     "0 cage, 2 no-free-candidate, 3 below-min-energy, "
                     "4 unreachable, 5 duplicate-pose, 6 same-escape");
          write_columns(g.create_group("cages"), cage_fields(), d.cages);
        }
      });
}

namespace {

// A direction's compact diagram (the pairs with positive persistence, their status, the counts).
void read_diagram(const h5::Group& p, const std::string& path, const std::string& dir,
                  DirectionCages& d) {
  auto bt = p.read_int32("birth_triangle"), dt = p.read_int32("death_tetrahedron");
  auto bv = p.read_double("birth"), dv = p.read_double("death");
  auto st = p.read_uint8("status");
  RowCheck(path, dir + "diagram/", bt.size())("death_tetrahedron", dt.size())("birth", bv.size())(
      "death", dv.size())("status", st.size());
  d.zero_persistence_pairs = p.attr_int("zero_persistence_pairs");
  d.best_pruned_energy = p.attr_double("best_pruned_energy");
  d.pruned_cages = p.attr_int("pruned_cages");
  const ValueCheck dg(path, dir + "diagram/");
  dg.attr("zero_persistence_pairs", d.zero_persistence_pairs, rule::count, ">= 0");
  dg.attr("pruned_cages", d.pruned_cages, rule::count, ">= 0");
  dg.attr(
      "best_pruned_energy", d.best_pruned_energy,
      [](double v) { return std::isfinite(v) || v == -INFINITY; }, "finite or -inf (none)");
  // Each triangle gives birth at most once, so sorted by birth triangle is increasing.
  dg.index("birth_triangle", bt, 0, INT32_MAX).increasing("birth_triangle", bt);
  dg.index("death_tetrahedron", dt, 0, INT32_MAX);
  dg.finite_or_inf("birth", bv).finite("death", dv);
  for (size_t i = 0; i < bt.size(); ++i)
    if (!(bv[i] > dv[i]))  // zero-persistence pairs are only counted, never rows
      dg.fail("birth", i, 1, format_number(bv[i]),
              ("above its death " + format_number(dv[i]) + ": positive persistence").c_str());
  dg.each(
      "status", st,
      [](uint8_t v) {
        return v <= kMaxPairStatus && PairStatus(v) != PairStatus::kZeroPersistence;
      },
      "a pair status: 0 or 2..6 (1, zero persistence, is never a row)");
  for (size_t i = 0; i < bt.size(); ++i) {
    d.pairs.push_back({bt[i], dt[i], bv[i], dv[i]});
    d.status.push_back(PairStatus(st[i]));
  }
}

// A direction's ranked cages (the cage table's columns) and what ties them to its diagram.
void read_direction_cages(const h5::Group& g, const std::string& path, const std::string& dir,
                          DirectionCages& d) {
  d.cages = read_columns<Cage>(g.open_group("cages"), cage_fields(), path, dir + "cages/");
  const size_t m = d.cages.size();
  const ValueCheck cg(path, dir + "cages/");
  for (size_t i = 0; i < m; ++i) {
    const Cage& c = d.cages[i];
    if (c.pair >= int64_t(d.pairs.size()))
      cg.fail("pair", i, 1, std::to_string(c.pair),
              ("in [0, " + std::to_string(d.pairs.size()) + ")").c_str());
    // The escape event is a triangle (>= 0) for an escape at a finite level, else -1 - t.
    if ((c.escape_event >= 0) != (c.escape_level != INFINITY))
      cg.fail("escape_event", i, 1, std::to_string(c.escape_event),
              c.escape_level == INFINITY ? "< 0: the cage is complete (escape_level +inf)"
                                         : ">= 0: the escape level is finite");
  }
  {
    // No two cages of a direction share an escape event (C is small: a sort is fine).
    std::vector<std::pair<int64_t, size_t>> events;
    for (size_t i = 0; i < m; ++i) events.push_back({d.cages[i].escape_event, i});
    std::sort(events.begin(), events.end());
    for (size_t j = 1; j < events.size(); ++j)
      if (events[j].first == events[j - 1].first)
        cg.fail(
            "escape_event", std::max(events[j].second, events[j - 1].second), 1,
            std::to_string(events[j].first),
            ("unlike row " + std::to_string(std::min(events[j].second, events[j - 1].second)) +
             "'s: one cage per escape event")
                .c_str());
  }
}

}  // namespace

CagesFile read_cages(const std::string& path) {
  h5::File f = h5::File::open(path, kCagesFormat, kCagesFormatVersion);
  CagesFile cf;
  const int64_t n = f.attr_int("num_directions");
  ValueCheck(path).attr("num_directions", n, rule::count, ">= 0");
  for (int64_t k = 0; k < n; ++k) {
    h5::Group g = f.open_group("directions/" + std::to_string(k));
    const std::string dir = "directions/" + std::to_string(k) + "/";
    DirectionCages d;
    d.angle_deg = g.attr_double("angle_deg");
    d.force = g.attr_double("force");
    ValueCheck(path, dir)
        .attr("angle_deg", d.angle_deg, rule::finite, "finite")
        .attr("force", d.force, rule::positive, "> 0 and finite");
    read_diagram(g.open_group("diagram"), path, dir, d);
    read_direction_cages(g, path, dir, d);
    cf.directions.push_back(std::move(d));
  }
  Provenance prov = read_provenance(f);
  cf.parameters = prov.parameters;
  cf.filtration_content_sha256 = cf.parameters["filtration_content_sha256"];
  cf.parameters.erase("filtration_content_sha256");
  cf.parameters.erase("cages_content_sha256");
  cf.threads = prov.threads;
  cf.ebcs_version = prov.version;
  cf.timings = read_timings(f);
  return cf;
}

}  // namespace ebcs
