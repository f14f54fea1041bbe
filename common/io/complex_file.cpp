#include "common/io/complex_file.h"

#include <cmath>
#include <cstring>
#include <utility>

#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/sha256.h"
#include "common/io/stage_file.h"
#include "common/lift/lift.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {

template <typename T, size_t K>
std::vector<T> flatten(const std::vector<std::array<T, K>>& v) {
  std::vector<T> out(v.size() * K);
  if (!v.empty()) std::memcpy(out.data(), v.data(), out.size() * sizeof(T));
  return out;
}
template <typename T, size_t K>
std::vector<std::array<T, K>> unflatten(const std::vector<T>& v) {
  std::vector<std::array<T, K>> out(v.size() / K);
  if (!out.empty()) std::memcpy(out.data(), v.data(), out.size() * K * sizeof(T));
  return out;
}

}  // namespace

std::string complex_content_sha256(const ComplexFile& c) {
  std::string text = c.samples_content_sha256;
  for (const auto& [k, v] : c.parameters) text += "\n" + k + "=" + v;
  return sha256_hex(text);
}

void write_complex(const std::string& path, const ComplexFile& c) {
  const Complex& cx = c.complex;
  std::map<std::string, std::string> params = c.parameters;
  params["samples_content_sha256"] = c.samples_content_sha256;
  params["complex_content_sha256"] = complex_content_sha256(c);
  write_stage_file(path, kComplexFormat, kComplexFormatVersion, "ebcs-triangulate", c.threads,
                   params, c.timings, [&](h5::File& f) {
                     f.set_attr("theta_scale", cx.theta_scale);
                     f.set_attr("period", cx.period);
                     f.set_attr("euler_characteristic", c.euler_whole);
                     f.set_attr("num_vertices", int64_t(cx.num_vertices()));
                     f.set_attr("num_edges", int64_t(cx.num_edges()));
                     f.set_attr("num_triangles", int64_t(cx.num_triangles()));
                     f.set_attr("num_tetrahedra", int64_t(cx.num_tetrahedra()));
                     f.set_attr("hidden_samples", c.hidden_samples);
                     f.set_attr("frame_points", c.frame_points);
                     f.set_attr("padding", c.padding);

                     h5::Group v = f.create_group("vertices");
                     v.write("position", flatten(cx.vertex_position), 3);
                     v.write("radius", cx.vertex_radius);
                     v.write("sample_index", cx.vertex_sample);
                     v.write("in_alpha", cx.vertex_in_alpha);
                     h5::Group e = f.create_group("edges");
                     e.write("vertices", flatten(cx.edges), 2);
                     e.write("shift", flatten(cx.edge_shift), 2);
                     e.write("in_alpha", cx.edge_in_alpha);
                     h5::Group t = f.create_group("triangles");
                     t.write("vertices", flatten(cx.triangles), 3);
                     t.write("shift", flatten(cx.triangle_shift), 3);
                     t.write("in_alpha", cx.triangle_in_alpha);
                     t.write("edges", flatten(cx.triangle_edges), 3);
                     t.write("cofaces", flatten(cx.triangle_cofaces), 2);
                     h5::Group k = f.create_group("tetrahedra");
                     k.write("vertices", flatten(cx.tetrahedra), 4);
                     k.write("shift", flatten(cx.tetrahedron_shift), 4);
                     k.write("in_alpha", cx.tetrahedron_in_alpha);
                     k.write("triangles", flatten(cx.tetrahedron_triangles), 4);
                     // (Version 1 also wrote tetrahedra/touches_outside, which no reader used and
                     // any can derive from triangles/cofaces.)

                     write_geometry(f, c.geometry);
                   });
}

ComplexFile read_complex(const std::string& path) {
  h5::File f = h5::File::open(path, kComplexFormat, kComplexFormatVersion);
  ComplexFile c;
  Complex& cx = c.complex;
  cx.theta_scale = f.attr_double("theta_scale");
  cx.period = f.attr_double("period");
  c.euler_whole = f.attr_int("euler_characteristic");
  c.hidden_samples = f.attr_int("hidden_samples");
  c.frame_points = f.attr_int("frame_points");
  c.padding = f.attr_double("padding");
  // Checked first: positions are checked against the period.
  const ValueCheck root(path);
  root.attr("theta_scale", cx.theta_scale, rule::positive, "> 0 and finite")
      .attr(
          "period", cx.period,
          [&](double v) {
            return std::isfinite(v) && std::abs(v / (kTwoPi * cx.theta_scale) - 1) < 1e-12;
          },
          "2 pi theta_scale")
      .attr("padding", c.padding, rule::non_negative, "finite and >= 0")
      .attr("hidden_samples", c.hidden_samples, rule::count, ">= 0")
      .attr("frame_points", c.frame_points, rule::count, ">= 0");

  // Read flat (row-major, as stored) so the checks can name the row and column.
  h5::Group v = f.open_group("vertices");
  const std::vector<double> position = v.read_double("position", 3);
  cx.vertex_radius = v.read_double("radius");
  cx.vertex_sample = v.read_int64("sample_index");
  cx.vertex_in_alpha = v.read_uint8("in_alpha");
  const size_t nv = position.size() / 3;
  RowCheck(path, "vertices/", nv)("radius", cx.vertex_radius.size())(
      "sample_index", cx.vertex_sample.size())("in_alpha", cx.vertex_in_alpha.size());

  h5::Group e = f.open_group("edges");
  const std::vector<int32_t> edges = e.read_int32("vertices", 2);
  const std::vector<int8_t> edge_shift = e.read_int8("shift", 2);
  cx.edge_in_alpha = e.read_uint8("in_alpha");
  const size_t ne = edges.size() / 2;
  RowCheck(path, "edges/", ne)("shift", edge_shift.size() / 2)("in_alpha", cx.edge_in_alpha.size());

  h5::Group t = f.open_group("triangles");
  const std::vector<int32_t> triangles = t.read_int32("vertices", 3);
  const std::vector<int8_t> triangle_shift = t.read_int8("shift", 3);
  cx.triangle_in_alpha = t.read_uint8("in_alpha");
  const std::vector<int32_t> triangle_edges = t.read_int32("edges", 3);
  const std::vector<int32_t> cofaces = t.read_int32("cofaces", 2);
  const size_t nt = triangles.size() / 3;
  RowCheck(path, "triangles/", nt)("shift", triangle_shift.size() / 3)(
      "in_alpha", cx.triangle_in_alpha.size())("edges", triangle_edges.size() / 3)(
      "cofaces", cofaces.size() / 2);

  h5::Group k = f.open_group("tetrahedra");
  const std::vector<int32_t> tetrahedra = k.read_int32("vertices", 4);
  const std::vector<int8_t> tetrahedron_shift = k.read_int8("shift", 4);
  cx.tetrahedron_in_alpha = k.read_uint8("in_alpha");
  const std::vector<int32_t> tetrahedron_triangles = k.read_int32("triangles", 4);
  const size_t nk = tetrahedra.size() / 4;
  RowCheck(path, "tetrahedra/", nk)("shift", tetrahedron_shift.size() / 4)(
      "in_alpha", cx.tetrahedron_in_alpha.size())("triangles", tetrahedron_triangles.size() / 4);

  // Every number: a corrupt file must not make later stages compute with NaN or read out of
  // bounds.
  const double period = cx.period;
  const int64_t samples = int64_t(nv) - c.frame_points + c.hidden_samples;  // in the samples file
  const ValueCheck check(path);
  check.finite("vertices/position", position, 3, 0)
      .finite("vertices/position", position, 3, 1)
      // z = s theta with theta < 2 pi, but the product can round up to the period itself.
      .each(
          "vertices/position", position, [&](double z) { return z >= 0 && z <= period; },
          "in [0, period]", 3, 2)
      .non_negative("vertices/radius", cx.vertex_radius)
      .index("vertices/sample_index", cx.vertex_sample, -1, samples)
      .flag("vertices/in_alpha", cx.vertex_in_alpha)
      .index("edges/vertices", edges, 0, int64_t(nv), 2)
      .index("edges/shift", edge_shift, 0, 1, 2, 0)
      .flag("edges/in_alpha", cx.edge_in_alpha)
      .index("triangles/vertices", triangles, 0, int64_t(nv), 3)
      .index("triangles/shift", triangle_shift, 0, 1, 3, 0)
      .flag("triangles/in_alpha", cx.triangle_in_alpha)
      .index("triangles/edges", triangle_edges, 0, int64_t(ne), 3)
      .index("triangles/cofaces", cofaces, kOutside, int64_t(nk), 2)
      .index("tetrahedra/vertices", tetrahedra, 0, int64_t(nv), 4)
      .index("tetrahedra/shift", tetrahedron_shift, 0, 1, 4, 0)
      .flag("tetrahedra/in_alpha", cx.tetrahedron_in_alpha)
      .index("tetrahedra/triangles", tetrahedron_triangles, 0, int64_t(nt), 4);
  // The recorded counts (what summaries and tools without the arrays show) must be the arrays'.
  const std::pair<const char*, size_t> counts[] = {
      {"num_vertices", nv}, {"num_edges", ne}, {"num_triangles", nt}, {"num_tetrahedra", nk}};
  for (const auto& [name, n] : counts)
    root.attr(
        name, f.attr_int(name), [n = n](int64_t x) { return x == int64_t(n); },
        ("the rows of its arrays, " + std::to_string(n)).c_str());

  cx.vertex_position = unflatten<double, 3>(position);
  cx.edges = unflatten<int32_t, 2>(edges);
  cx.edge_shift = unflatten<int8_t, 2>(edge_shift);
  cx.triangles = unflatten<int32_t, 3>(triangles);
  cx.triangle_shift = unflatten<int8_t, 3>(triangle_shift);
  cx.triangle_edges = unflatten<int32_t, 3>(triangle_edges);
  cx.triangle_cofaces = unflatten<int32_t, 2>(cofaces);
  cx.tetrahedra = unflatten<int32_t, 4>(tetrahedra);
  cx.tetrahedron_shift = unflatten<int8_t, 4>(tetrahedron_shift);
  cx.tetrahedron_triangles = unflatten<int32_t, 4>(tetrahedron_triangles);

  c.geometry = read_geometry(f);
  Provenance p = read_provenance(f);
  c.parameters = p.parameters;
  c.samples_content_sha256 = c.parameters["samples_content_sha256"];
  c.parameters.erase("samples_content_sha256");
  c.parameters.erase("complex_content_sha256");
  c.threads = p.threads;
  c.ebcs_version = p.version;
  c.timings = read_timings(f);
  return c;
}

}  // namespace ebcs
