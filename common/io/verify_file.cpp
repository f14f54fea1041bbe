#include "common/io/verify_file.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/record_columns.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"
#include "common/verify/verified_cage_fields.h"

namespace ebcs {

void write_verify(const std::string& path, const VerifyFile& v) {
  write_stage_file(path, kVerifyFormat, kVerifyFormatVersion, "ebcs-verify", v.threads,
                   v.parameters, v.timings, [&](h5::File& f) {
                     f.set_attr("num_directions", int64_t(v.directions.size()));
                     f.set_attr("tolerance", v.tolerance);
                     for (size_t k = 0; k < v.directions.size(); ++k) {
                       const VerifiedDirection& d = v.directions[k];
                       h5::Group g = f.create_group("directions/" + std::to_string(k));
                       g.set_attr("angle_deg", d.angle_deg);
                       g.set_attr("force", d.force);
                       g.set_attr("cages_file", d.cages_file);
                       // No path found: the upper bounds are +inf, whatever the record holds.
                       std::vector<VerifiedCage> rows = d.cages;
                       std::vector<int64_t> offset{0};
                       std::vector<double> path;
                       for (VerifiedCage& c : rows) {
                         if (!c.found) c.escape_level_upper = c.escape_energy_upper = INFINITY;
                         for (const Pose& p : c.path) path.insert(path.end(), {p.x, p.y, p.theta});
                         offset.push_back(offset.back() + int64_t(c.path.size()));
                       }
                       write_columns(g.create_group("cages"), verified_cage_fields(), rows);
                       h5::Group p = g.create_group("paths");
                       p.write("offset", offset);
                       p.write("poses", path, 3);
                     }
                   });
}

VerifyFile read_verify(const std::string& path) {
  h5::File f = h5::File::open(path, kVerifyFormat, kVerifyFormatVersion);
  VerifyFile v;
  v.tolerance = f.attr_double("tolerance");
  const int64_t n = f.attr_int("num_directions");
  ValueCheck(path)
      .attr("tolerance", v.tolerance, rule::non_negative, "finite and >= 0")
      .attr("num_directions", n, rule::count, ">= 0");
  for (int64_t k = 0; k < n; ++k) {
    h5::Group g = f.open_group("directions/" + std::to_string(k));
    VerifiedDirection d;
    d.angle_deg = g.attr_double("angle_deg");
    d.force = g.attr_double("force");
    d.cages_file = g.attr_string("cages_file");
    const std::string dir = "directions/" + std::to_string(k) + "/";
    d.cages = read_columns<VerifiedCage>(g.open_group("cages"), verified_cage_fields(), path,
                                         dir + "cages/");
    h5::Group p = g.open_group("paths");
    const auto offset = p.read_int64("offset");
    const auto poses = p.read_double("poses", 3);
    const size_t m = d.cages.size();
    require_rows(path, dir + "paths/offset", offset.size(), m + 1);
    const ValueCheck paths(path, dir + "paths/");
    ValueCheck(path, dir)
        .attr("angle_deg", d.angle_deg, rule::finite, "finite")
        .attr("force", d.force, rule::positive, "> 0 and finite");
    if (offset[0] != 0) paths.fail("offset", 0, 1, std::to_string(offset[0]), "0");
    for (size_t i = 0; i < m; ++i)
      if (offset[i + 1] < offset[i])
        paths.fail("offset", i + 1, 1, std::to_string(offset[i + 1]),
                   (">= row " + std::to_string(i) + "'s " + std::to_string(offset[i])).c_str());
    require_rows(path, dir + "paths/poses", poses.size() / 3, size_t(offset[m]));
    // Path poses are checked segments between poses; theta need not be wrapped, but finite.
    paths.finite("poses", poses, 3);
    for (size_t i = 0; i < m; ++i)
      for (int64_t j = offset[i]; j < offset[i + 1]; ++j)
        d.cages[i].path.push_back({poses[3 * j], poses[3 * j + 1], poses[3 * j + 2]});
    v.directions.push_back(std::move(d));
  }
  Provenance prov = read_provenance(f);
  v.parameters = prov.parameters;
  v.threads = prov.threads;
  v.ebcs_version = prov.version;
  v.timings = read_timings(f);
  return v;
}

}  // namespace ebcs
