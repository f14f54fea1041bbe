#include "common/io/verify_file.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"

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
                       std::vector<int64_t> index, offset{0};
                       std::vector<double> pose, pot, lower, level_upper, upper, secs, len, path;
                       std::vector<uint8_t> found, broken;
                       std::vector<std::string> planner;
                       for (const VerifiedCage& c : d.cages) {
                         index.push_back(c.cage_index);
                         pose.insert(pose.end(), {c.pose.x, c.pose.y, c.pose.theta});
                         pot.push_back(c.potential);
                         lower.push_back(c.escape_energy);
                         found.push_back(c.found);
                         level_upper.push_back(c.found ? c.escape_level_upper : INFINITY);
                         upper.push_back(c.found ? c.escape_energy_upper : INFINITY);
                         broken.push_back(c.broken);
                         secs.push_back(c.seconds);
                         len.push_back(c.path_length);
                         planner.push_back(c.planner);
                         for (const Pose& p : c.path) path.insert(path.end(), {p.x, p.y, p.theta});
                         offset.push_back(offset.back() + int64_t(c.path.size()));
                       }
                       h5::Group c = g.create_group("cages");
                       c.write("cage_index", index);
                       c.write("pose", pose, 3);
                       c.write("potential", pot);
                       c.write("escape_energy", lower);
                       c.write("found", found);
                       c.write("escape_level_upper", level_upper);
                       c.write("escape_energy_upper", upper);
                       c.write("broken", broken);
                       c.write("seconds", secs);
                       c.write("path_length", len);
                       c.write_strings("planner", planner);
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
    h5::Group c = g.open_group("cages");
    const auto index = c.read_int64("cage_index");
    const auto pose = c.read_double("pose", 3);
    const auto pot = c.read_double("potential");
    const auto lower = c.read_double("escape_energy");
    const auto found = c.read_uint8("found");
    const auto level_upper = c.read_double("escape_level_upper");
    const auto upper = c.read_double("escape_energy_upper");
    const auto broken = c.read_uint8("broken");
    const auto secs = c.read_double("seconds");
    const auto len = c.read_double("path_length");
    const auto planner = c.read_strings("planner");
    h5::Group p = g.open_group("paths");
    const auto offset = p.read_int64("offset");
    const auto poses = p.read_double("poses", 3);
    const size_t m = index.size();
    const std::string dir = "directions/" + std::to_string(k) + "/";
    RowCheck(path, dir + "cages/", m)("pose", pose.size() / 3)("potential", pot.size())(
        "escape_energy", lower.size())("found", found.size())(
        "escape_level_upper", level_upper.size())("escape_energy_upper", upper.size())(
        "broken", broken.size())("seconds", secs.size())("path_length", len.size())("planner",
                                                                                    planner.size());
    require_rows(path, dir + "paths/offset", offset.size(), m + 1);
    const ValueCheck cages(path, dir + "cages/"), paths(path, dir + "paths/");
    ValueCheck(path, dir)
        .attr("angle_deg", d.angle_deg, rule::finite, "finite")
        .attr("force", d.force, rule::positive, "> 0 and finite");
    cages.index("cage_index", index, 0, INT64_MAX)
        .poses("pose", pose)
        .finite("potential", pot)
        .each(
            "escape_energy", lower, [](double x) { return x >= 0; }, ">= 0 or +inf")
        .flag("found", found)
        .finite_or_inf("escape_level_upper", level_upper)
        .finite_or_inf("escape_energy_upper", upper)
        .flag("broken", broken)
        .non_negative("seconds", secs)
        .non_negative("path_length", len);
    if (offset[0] != 0) paths.fail("offset", 0, 1, std::to_string(offset[0]), "0");
    for (size_t i = 0; i < m; ++i)
      if (offset[i + 1] < offset[i])
        paths.fail("offset", i + 1, 1, std::to_string(offset[i + 1]),
                   (">= row " + std::to_string(i) + "'s " + std::to_string(offset[i])).c_str());
    require_rows(path, dir + "paths/poses", poses.size() / 3, size_t(offset[m]));
    // Path poses are checked segments between poses; theta need not be wrapped, but finite.
    paths.finite("poses", poses, 3);
    for (size_t i = 0; i < m; ++i) {
      VerifiedCage vc;
      vc.cage_index = index[i];
      vc.pose = {pose[3 * i], pose[3 * i + 1], pose[3 * i + 2]};
      vc.potential = pot[i];
      vc.escape_energy = lower[i];
      vc.found = found[i] != 0;
      vc.escape_level_upper = level_upper[i];
      vc.escape_energy_upper = upper[i];
      vc.broken = broken[i] != 0;
      vc.seconds = secs[i];
      vc.path_length = len[i];
      vc.planner = planner[i];
      for (int64_t j = offset[i]; j < offset[i + 1]; ++j)
        vc.path.push_back({poses[3 * j], poses[3 * j + 1], poses[3 * j + 2]});
      d.cages.push_back(std::move(vc));
    }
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
