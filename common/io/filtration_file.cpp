#include "common/io/filtration_file.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "common/util/text.h"
#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/util/sha256.h"
#include "common/io/stage_file.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {
const char* kDimName[4] = {"vertex_value", "edge_value", "triangle_value", "tetrahedron_value"};
}  // namespace

std::string filtration_content_sha256(const std::string& complex_hash,
                                      const std::vector<double>& angles, double force,
                                      int carve_cages) {
  // The value rule is part of what the values are computed from: a change of rule must not
  // reuse a file of the old one. Without carving the text is what it was before carving
  // existed (the values are the same).
  std::string text = complex_hash + "\nforce=" + exact_text(force) + "\nvalues=" + kFiltrationValueRule;
  if (carve_cages != 0)
    text += "\ncarve_cages=" + std::to_string(carve_cages) + "\ncarving=" + kCarvingRule;
  for (double a : angles) text += "\nangle=" + exact_text(a);
  return sha256_hex(text);
}

void write_filtration(const std::string& path, const FiltrationFile& ff) {
  std::vector<double> angles;
  for (const Filtration& d : ff.directions) angles.push_back(d.angle_deg);
  const double force = ff.directions.empty() ? 1.0 : ff.directions[0].force;
  std::map<std::string, std::string> params = {
      {"complex_content_sha256", ff.complex_content_sha256},
      {"force", exact_text(force)},
      // The value rule (common/persistence/filtration.h): ebcs-filtration always uses the
      // default, kCovered.
      {"values", kFiltrationValueRule},
      {"carve_cages", std::to_string(ff.carve_cages)},
      {"filtration_content_sha256",
       filtration_content_sha256(ff.complex_content_sha256, angles, force, ff.carve_cages)}};
  if (ff.carve_cages != 0) params["carving"] = kCarvingRule;
  if (!ff.carved.empty() && ff.carved.size() != ff.directions.size())
    throw std::invalid_argument("write_filtration: one carving report per direction, or none");
  write_stage_file(path, kFiltrationFormat, kFiltrationFormatVersion, "ebcs-filtration", ff.threads,
                   params, ff.timings, [&](h5::File& f) {
                     f.set_attr("num_directions", int64_t(ff.directions.size()));
                     for (size_t k = 0; k < ff.directions.size(); ++k) {
                       const Filtration& d = ff.directions[k];
                       h5::Group g = f.create_group("directions/" + std::to_string(k));
                       g.set_attr("angle_deg", d.angle_deg);
                       g.set_attr("force", d.force);
                       if (!ff.carved.empty()) {
                         const CarveReport& r = ff.carved[k];
                         g.set_attr("carved_cages", r.cages);
                         g.set_attr("carved_simplices", r.simplices);
                         g.set_attr("carved_balls", r.balls);
                         g.set_attr("carve_evaluations", r.evaluations);
                         g.set_attr("certificate_evaluations", r.certificate_evaluations);
                       }
                       for (int dim = 0; dim < 4; ++dim) g.write(kDimName[dim], d.value[dim]);
                       g.write("order", d.order);
                     }
                     f.write("angles_deg", angles);
                   });
}

// One direction's values and order, read: no NaN or -inf value (a value is a potential, or
// +inf inside A), and `order` exactly the filtration order of these values (common/
// persistence/filtration.h): every entry a simplex of some dimension, each once (a seen
// bitmap), in decreasing value with ties in increasing SimplexId (lower dimension, then lower
// index). One linear pass, no sort.
static void check_direction(const std::string& path, const std::string& dir, const Filtration& d) {
  const ValueCheck check(path, dir);
  check.attr("angle_deg", d.angle_deg, rule::finite, "finite")
      .attr("force", d.force, rule::positive, "> 0 and finite");
  for (int dim = 0; dim < 4; ++dim) check.finite_or_inf(kDimName[dim], d.value[dim]);
  std::vector<uint8_t> seen[4];
  for (int dim = 0; dim < 4; ++dim) seen[dim].assign(d.value[dim].size(), 0);
  double prev_value = INFINITY;
  int64_t prev_id = -1;
  for (size_t p = 0; p < d.order.size(); ++p) {
    const int64_t id = d.order[p];
    const int dim = id < 0 ? -1 : SimplexId::dim(id);
    if (dim < 0 || dim > 3 || SimplexId::index(id) >= int64_t(d.value[dim].size()))
      check.fail("order", p, 1, std::to_string(id),
                 "dim << 40 | index of a simplex: dim 0..3, index below its count");
    const size_t i = size_t(SimplexId::index(id));
    if (seen[dim][i])
      check.fail("order", p, 1, std::to_string(id), "a simplex not listed before: a permutation");
    seen[dim][i] = 1;
    const double v = d.value[dim][i];
    // -0 == +0, as in the order's key.
    if (!(v < prev_value || (v == prev_value && id > prev_id)))
      check.fail(
          "order", p, 1, std::to_string(id) + " (value " + format_number(v) + ")",
          ("a value below row " + std::to_string(p - 1) + "'s " + format_number(prev_value) +
           ", or equal to it with a larger dim << 40 | index than " + std::to_string(prev_id))
              .c_str());
    prev_value = v;
    prev_id = id;
  }
}

static FiltrationFile read_impl(const std::string& path, int only, bool header_only) {
  h5::File f = h5::File::open(path, kFiltrationFormat, kFiltrationFormatVersion);
  FiltrationFile ff;
  const int64_t n = f.attr_int("num_directions");
  ValueCheck(path).attr("num_directions", n, rule::count, ">= 0");
  Provenance p = read_provenance(f);
  ff.complex_content_sha256 = p.parameters["complex_content_sha256"];
  {
    // Files from before carving have no record: they were not carved.
    const auto it = p.parameters.find("carve_cages");
    ff.carve_cages = 0;
    if (it != p.parameters.end()) {
      char* end = nullptr;
      const long v = std::strtol(it->second.c_str(), &end, 10);
      if (it->second.empty() || *end != '\0' || v < 0 || v > 1000000)
        throw InvalidValueError(path + ": provenance/parameters/carve_cages is '" + it->second +
                                "', not a count");
      ff.carve_cages = int(v);
    }
  }
  ff.threads = p.threads;
  ff.ebcs_version = p.version;
  ff.timings = read_timings(f);
  if (only >= n) throw InputError(path + ": has no direction " + std::to_string(only));
  for (int64_t k = 0; k < n; ++k) {
    const std::string dir = "directions/" + std::to_string(k) + "/";
    h5::Group g = f.open_group("directions/" + std::to_string(k));
    Filtration d;
    d.angle_deg = g.attr_double("angle_deg");
    d.force = g.attr_double("force");
    if (g.has_attr("carved_simplices")) {
      CarveReport r;
      r.cages = g.attr_int("carved_cages");
      r.simplices = g.attr_int("carved_simplices");
      r.balls = g.attr_int("carved_balls");
      r.evaluations = g.attr_int("carve_evaluations");
      if (g.has_attr("certificate_evaluations"))
        r.certificate_evaluations = g.attr_int("certificate_evaluations");
      ff.carved.push_back(r);
    }
    if (!header_only && (only < 0 || only == k)) {
      for (int dim = 0; dim < 4; ++dim) d.value[dim] = g.read_double(kDimName[dim]);
      d.order = g.read_int64("order");
      size_t total = 0;
      for (int dim = 0; dim < 4; ++dim) total += d.value[dim].size();
      // One row per simplex of the four value datasets.
      require_rows(path, dir + "order", d.order.size(), total);
      check_direction(path, dir, d);
    } else {
      ValueCheck(path, dir)
          .attr("angle_deg", d.angle_deg, rule::finite, "finite")
          .attr("force", d.force, rule::positive, "> 0 and finite");
    }
    ff.directions.push_back(std::move(d));
  }
  // The root copy of the angles (for tools that list directions) must be the directions'.
  const std::vector<double> angles = f.read_double("angles_deg");
  require_rows(path, "angles_deg", angles.size(), size_t(n));
  for (size_t k = 0; k < angles.size(); ++k)
    if (!(angles[k] == ff.directions[k].angle_deg))
      ValueCheck(path).fail("angles_deg", k, 1, format_number(angles[k]),
                            ("directions/" + std::to_string(k) + "'s angle_deg, " +
                             format_number(ff.directions[k].angle_deg))
                                .c_str());
  return ff;
}

FiltrationFile read_filtration(const std::string& path, int only) {
  return read_impl(path, only, false);
}
FiltrationFile read_filtration_header(const std::string& path) { return read_impl(path, -1, true); }

void check_filtration_matches(const std::string& path, size_t k, const Filtration& d,
                              const Complex& c) {
  const ValueCheck check(path, "directions/" + std::to_string(k) + "/");
  const std::vector<uint8_t>* in_alpha[4] = {&c.vertex_in_alpha, &c.edge_in_alpha,
                                             &c.triangle_in_alpha, &c.tetrahedron_in_alpha};
  const char* what[4] = {"vertices", "edges", "triangles", "tetrahedra"};
  for (int dim = 0; dim < 4; ++dim) {
    if (d.value[dim].size() != in_alpha[dim]->size())
      throw InvalidValueError(check.dataset(kDimName[dim]) + " has " +
                              std::to_string(d.value[dim].size()) + " rows, the complex has " +
                              std::to_string(in_alpha[dim]->size()) + " " + what[dim]);
    const std::vector<uint8_t>& a = *in_alpha[dim];
    const std::vector<double>& v = d.value[dim];
    // Edges and triangles outside A are +inf too where their balls cover them whole
    // (cover_bounds.h, kFullyCovered) or the walls are certified, tetrahedra where a pocket is
    // (common/cages/certified_walls.h); vertices outside A never are.
    const bool may_be_covered = dim >= 1;
    for (size_t i = 0; i < v.size(); ++i)
      if (a[i] ? v[i] != INFINITY : (v[i] == INFINITY && !may_be_covered))
        check.fail(kDimName[dim], i, 1, format_number(v[i]),
                   a[i] ? "+inf: the simplex is in A" : "finite: the simplex is not in A");
  }
  // A pocket is closed: a tetrahedron outside A is +inf only if its four triangles are.
  if (c.tetrahedron_triangles.size() == d.value[3].size())
    for (size_t t = 0; t < d.value[3].size(); ++t) {
      if (c.tetrahedron_in_alpha[t] || d.value[3][t] != INFINITY) continue;
      for (const int32_t f : c.tetrahedron_triangles[t])
        if (f >= 0 && size_t(f) < d.value[2].size() && d.value[2][size_t(f)] != INFINITY)
          check.fail(kDimName[3], t, 1, format_number(d.value[3][t]),
                     "finite: the tetrahedron is not in A and has a finite triangle");
    }
  // Faces before cofaces: each simplex's faces stand earlier in the order. With the reader's
  // checks (values non-increasing along the order) this also makes f(face) >= f(coface).
  const FiltrationPositions pos = filtration_positions(d);
  // The complex must be whole (as read_complex gives it); anything else is a caller's bug.
  if (c.edges.size() != pos[1].size() || c.triangle_edges.size() != pos[2].size() ||
      c.tetrahedron_triangles.size() != pos[3].size())
    throw std::invalid_argument("check_filtration_matches: the complex's arrays differ in length");
  auto faces_first = [&](int dim, size_t i, const int32_t* faces, int count) {
    const int64_t p = pos[dim][i];
    for (int j = 0; j < count; ++j) {
      if (faces[j] < 0 || size_t(faces[j]) >= pos[dim - 1].size())
        throw std::invalid_argument("check_filtration_matches: a face index out of range");
      if (!(pos[dim - 1][size_t(faces[j])] < p))
        check.fail(
            "order", size_t(p), 1, std::to_string(SimplexId::make(dim, int64_t(i))),
            ("after its face " + std::to_string(SimplexId::make(dim - 1, int64_t(faces[j]))) +
             " (row " + std::to_string(pos[dim - 1][size_t(faces[j])]) + "): faces before cofaces")
                .c_str());
    }
  };
  for (size_t i = 0; i < c.edges.size(); ++i) faces_first(1, i, c.edges[i].data(), 2);
  for (size_t i = 0; i < c.triangle_edges.size(); ++i)
    faces_first(2, i, c.triangle_edges[i].data(), 3);
  for (size_t i = 0; i < c.tetrahedron_triangles.size(); ++i)
    faces_first(3, i, c.tetrahedron_triangles[i].data(), 4);
}

}  // namespace ebcs
