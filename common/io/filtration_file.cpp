#include "common/io/filtration_file.h"

#include <cstdio>

#include "common/util/text.h"
#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/sha256.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {
const char* kDimName[4] = {"vertex_value", "edge_value", "triangle_value", "tetrahedron_value"};
}  // namespace

std::string filtration_content_sha256(const std::string& complex_hash,
                                      const std::vector<double>& angles, double force) {
  std::string text = complex_hash + "\nforce=" + exact_text(force);
  for (double a : angles) text += "\nangle=" + exact_text(a);
  return sha256_hex(text);
}

void write_filtration(const std::string& path, const FiltrationFile& ff) {
  std::vector<double> angles;
  for (const Filtration& d : ff.directions) angles.push_back(d.angle_deg);
  const double force = ff.directions.empty() ? 1.0 : ff.directions[0].force;
  const std::map<std::string, std::string> params = {
      {"complex_content_sha256", ff.complex_content_sha256},
      {"force", exact_text(force)},
      // The value rule (common/persistence/filtration.h): ebcs-filtration always uses the
      // ball-aware bound.
      {"values", "ball-aware"},
      {"filtration_content_sha256",
       filtration_content_sha256(ff.complex_content_sha256, angles, force)}};
  write_stage_file(path, kFiltrationFormat, kFiltrationFormatVersion, "ebcs-filtration", ff.threads,
                   params, ff.timings, [&](h5::File& f) {
                     f.set_attr("num_directions", int64_t(ff.directions.size()));
                     for (size_t k = 0; k < ff.directions.size(); ++k) {
                       const Filtration& d = ff.directions[k];
                       h5::Group g = f.create_group("directions/" + std::to_string(k));
                       g.set_attr("angle_deg", d.angle_deg);
                       g.set_attr("force", d.force);
                       for (int dim = 0; dim < 4; ++dim) g.write(kDimName[dim], d.value[dim]);
                       g.write("order", d.order);
                     }
                     f.write("angles_deg", angles);
                   });
}

static FiltrationFile read_impl(const std::string& path, int only, bool header_only) {
  h5::File f = h5::File::open(path, kFiltrationFormat, kFiltrationFormatVersion);
  FiltrationFile ff;
  const int64_t n = f.attr_int("num_directions");
  Provenance p = read_provenance(f);
  ff.complex_content_sha256 = p.parameters["complex_content_sha256"];
  ff.threads = p.threads;
  ff.ebcs_version = p.version;
  ff.timings = read_timings(f);
  if (only >= n) throw InputError(path + ": has no direction " + std::to_string(only));
  for (int64_t k = 0; k < n; ++k) {
    h5::Group g = f.open_group("directions/" + std::to_string(k));
    Filtration d;
    d.angle_deg = g.attr_double("angle_deg");
    d.force = g.attr_double("force");
    if (!header_only && (only < 0 || only == k)) {
      for (int dim = 0; dim < 4; ++dim) d.value[dim] = g.read_double(kDimName[dim]);
      d.order = g.read_int64("order");
      size_t total = 0;
      for (int dim = 0; dim < 4; ++dim) total += d.value[dim].size();
      // One row per simplex of the four value datasets.
      require_rows(path, "directions/" + std::to_string(k) + "/order", d.order.size(), total);
    }
    ff.directions.push_back(std::move(d));
  }
  return ff;
}

FiltrationFile read_filtration(const std::string& path, int only) {
  return read_impl(path, only, false);
}
FiltrationFile read_filtration_header(const std::string& path) { return read_impl(path, -1, true); }

}  // namespace ebcs
