#include "common/io/complex_file.h"

#include <cmath>
#include <cstdlib>
#include <utility>

#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/util/sha256.h"
#include "common/io/stage_file.h"
#include "common/lift/lift.h"
#include "common/util/errors.h"

namespace ebcs {
std::array<int64_t, 4> complex_rows(const ComplexFile& c) {
  if (!c.arrays_read) return c.recorded_rows;
  const Complex& cx = c.complex;
  return {int64_t(cx.num_vertices()), int64_t(cx.num_edges()), int64_t(cx.num_triangles()),
          int64_t(cx.num_tetrahedra())};
}

RadiusRule complex_radius_rule(const ComplexFile& c) {
  auto number = [&](const char* key) {
    const auto it = c.parameters.find(key);
    if (it == c.parameters.end())
      throw InputError(std::string("the complex records no sampling parameter '") + key +
                       "' (needed to certify balls of its own; --carve-cages 0 does without)");
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (it->second.empty() || *end != '\0')
      throw InputError(std::string("the complex's sampling parameter '") + key + "' is not a number");
    return v;
  };
  RadiusRule r;
  r.theta_scale = c.complex.theta_scale;
  r.nu = number("nu");
  r.eps = number("eps");
  r.rho = c.geometry.rho;
  const auto it = c.parameters.find("radius_bound");
  r.per_piece = radius_rule_per_piece(it == c.parameters.end() ? "support" : it->second);
  if (!(r.theta_scale > 0) || !(r.nu > 0 && r.nu <= 1) || !(r.eps >= 0))
    throw InputError("the complex's sampling parameters are out of range (theta scale, nu, eps)");
  return r;
}

std::string complex_depth_backend(const ComplexFile& c) {
  const auto it = c.parameters.find("depth_backend");
  return it == c.parameters.end() ? std::string(kDefaultDepthBackend) : it->second;
}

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
                     v.write_rows("position", cx.vertex_position);
                     v.write("radius", cx.vertex_radius);
                     v.write("sample_index", cx.vertex_sample);
                     v.write("in_alpha", cx.vertex_in_alpha);
                     h5::Group e = f.create_group("edges");
                     e.write_rows("vertices", cx.edges);
                     e.write_rows("shift", cx.edge_shift);
                     e.write("in_alpha", cx.edge_in_alpha);
                     h5::Group t = f.create_group("triangles");
                     t.write_rows("vertices", cx.triangles);
                     t.write_rows("shift", cx.triangle_shift);
                     t.write("in_alpha", cx.triangle_in_alpha);
                     t.write_rows("edges", cx.triangle_edges);
                     t.write_rows("cofaces", cx.triangle_cofaces);
                     h5::Group k = f.create_group("tetrahedra");
                     k.write_rows("vertices", cx.tetrahedra);
                     k.write_rows("shift", cx.tetrahedron_shift);
                     k.write("in_alpha", cx.tetrahedron_in_alpha);
                     k.write_rows("triangles", cx.tetrahedron_triangles);
                     // (Version 1 also wrote tetrahedra/touches_outside, which no reader used and
                     // any can derive from triangles/cofaces.)

                     write_geometry(f, c.geometry);
                   });
}

namespace {

// Root attributes, geometry and provenance: everything but the arrays.
ComplexFile read_header(const h5::File& f, const std::string& path) {
  ComplexFile c;
  Complex& cx = c.complex;
  cx.theta_scale = f.attr_double("theta_scale");
  cx.period = f.attr_double("period");
  c.euler_whole = f.attr_int("euler_characteristic");
  c.hidden_samples = f.attr_int("hidden_samples");
  c.frame_points = f.attr_int("frame_points");
  c.padding = f.attr_double("padding");
  const char* names[4] = {"num_vertices", "num_edges", "num_triangles", "num_tetrahedra"};
  for (int d = 0; d < 4; ++d) c.recorded_rows[size_t(d)] = f.attr_int(names[d]);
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
  for (int d = 0; d < 4; ++d) root.attr(names[d], c.recorded_rows[size_t(d)], rule::count, ">= 0");

  c.geometry = read_geometry(f);
  Provenance p = read_provenance(f);
  c.parameters = p.parameters;
  c.samples_content_sha256 = c.parameters["samples_content_sha256"];
  c.parameters.erase("samples_content_sha256");
  c.parameters.erase("complex_content_sha256");
  c.threads = p.threads;
  c.ebcs_version = p.version;
  c.timings = read_timings(f);
  c.arrays_read = false;
  return c;
}

}  // namespace

ComplexFile read_complex_header(const std::string& path) {
  h5::File f = h5::File::open(path, kComplexFormat, kComplexFormatVersion);
  return read_header(f, path);
}

ComplexFile read_complex(const std::string& path) {
  h5::File f = h5::File::open(path, kComplexFormat, kComplexFormatVersion);
  ComplexFile c = read_header(f, path);
  Complex& cx = c.complex;
  const ValueCheck root(path);
  // Read straight into the complex's rows; the checks see them row-major, as stored, so
  // they can name the row and column.
  h5::Group v = f.open_group("vertices");
  cx.vertex_position = v.read_rows<double, 3>("position");
  const auto& position = cx.vertex_position;
  cx.vertex_radius = v.read_double("radius");
  cx.vertex_sample = v.read_int64("sample_index");
  cx.vertex_in_alpha = v.read_uint8("in_alpha");
  const size_t nv = position.size();
  RowCheck(path, "vertices/", nv)("radius", cx.vertex_radius.size())(
      "sample_index", cx.vertex_sample.size())("in_alpha", cx.vertex_in_alpha.size());

  h5::Group e = f.open_group("edges");
  cx.edges = e.read_rows<int32_t, 2>("vertices");
  const auto& edges = cx.edges;
  cx.edge_shift = e.read_rows<int8_t, 2>("shift");
  cx.edge_in_alpha = e.read_uint8("in_alpha");
  const size_t ne = edges.size();
  RowCheck(path, "edges/", ne)("shift", cx.edge_shift.size())("in_alpha", cx.edge_in_alpha.size());

  h5::Group t = f.open_group("triangles");
  cx.triangles = t.read_rows<int32_t, 3>("vertices");
  const auto& triangles = cx.triangles;
  cx.triangle_shift = t.read_rows<int8_t, 3>("shift");
  cx.triangle_in_alpha = t.read_uint8("in_alpha");
  cx.triangle_edges = t.read_rows<int32_t, 3>("edges");
  cx.triangle_cofaces = t.read_rows<int32_t, 2>("cofaces");
  const size_t nt = triangles.size();
  RowCheck(path, "triangles/", nt)("shift", cx.triangle_shift.size())(
      "in_alpha", cx.triangle_in_alpha.size())("edges", cx.triangle_edges.size())(
      "cofaces", cx.triangle_cofaces.size());

  h5::Group k = f.open_group("tetrahedra");
  cx.tetrahedra = k.read_rows<int32_t, 4>("vertices");
  const auto& tetrahedra = cx.tetrahedra;
  cx.tetrahedron_shift = k.read_rows<int8_t, 4>("shift");
  cx.tetrahedron_in_alpha = k.read_uint8("in_alpha");
  cx.tetrahedron_triangles = k.read_rows<int32_t, 4>("triangles");
  const size_t nk = tetrahedra.size();
  RowCheck(path, "tetrahedra/", nk)("shift", cx.tetrahedron_shift.size())(
      "in_alpha", cx.tetrahedron_in_alpha.size())("triangles", cx.tetrahedron_triangles.size());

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
      .index("edges/shift", cx.edge_shift, 0, 1, 2, 0)
      .flag("edges/in_alpha", cx.edge_in_alpha)
      .index("triangles/vertices", triangles, 0, int64_t(nv), 3)
      .index("triangles/shift", cx.triangle_shift, 0, 1, 3, 0)
      .flag("triangles/in_alpha", cx.triangle_in_alpha)
      .index("triangles/edges", cx.triangle_edges, 0, int64_t(ne), 3)
      .index("triangles/cofaces", cx.triangle_cofaces, kOutside, int64_t(nk), 2)
      .index("tetrahedra/vertices", tetrahedra, 0, int64_t(nv), 4)
      .index("tetrahedra/shift", cx.tetrahedron_shift, 0, 1, 4, 0)
      .flag("tetrahedra/in_alpha", cx.tetrahedron_in_alpha)
      .index("tetrahedra/triangles", cx.tetrahedron_triangles, 0, int64_t(nt), 4);
  // The recorded counts (what summaries and tools without the arrays show) must be the arrays'.
  const std::pair<const char*, size_t> counts[] = {
      {"num_vertices", nv}, {"num_edges", ne}, {"num_triangles", nt}, {"num_tetrahedra", nk}};
  for (const auto& [name, n] : counts)
    root.attr(
        name, f.attr_int(name), [n = n](int64_t x) { return x == int64_t(n); },
        ("the rows of its arrays, " + std::to_string(n)).c_str());
  c.arrays_read = true;
  return c;
}

}  // namespace ebcs
