#include "common/io/complex_file.h"

#include <cstring>

#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/sha256.h"
#include "common/io/stage_file.h"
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

  h5::Group v = f.open_group("vertices");
  cx.vertex_position = unflatten<double, 3>(v.read_double("position", 3));
  cx.vertex_radius = v.read_double("radius");
  cx.vertex_sample = v.read_int64("sample_index");
  cx.vertex_in_alpha = v.read_uint8("in_alpha");
  const size_t nv = cx.vertex_position.size();
  require_rows(path, "vertices/radius", cx.vertex_radius.size(), nv);
  require_rows(path, "vertices/sample_index", cx.vertex_sample.size(), nv);
  require_rows(path, "vertices/in_alpha", cx.vertex_in_alpha.size(), nv);

  h5::Group e = f.open_group("edges");
  cx.edges = unflatten<int32_t, 2>(e.read_int32("vertices", 2));
  cx.edge_shift = unflatten<int8_t, 2>(e.read_int8("shift", 2));
  cx.edge_in_alpha = e.read_uint8("in_alpha");
  require_rows(path, "edges/shift", cx.edge_shift.size(), cx.edges.size());
  require_rows(path, "edges/in_alpha", cx.edge_in_alpha.size(), cx.edges.size());

  h5::Group t = f.open_group("triangles");
  cx.triangles = unflatten<int32_t, 3>(t.read_int32("vertices", 3));
  cx.triangle_shift = unflatten<int8_t, 3>(t.read_int8("shift", 3));
  cx.triangle_in_alpha = t.read_uint8("in_alpha");
  cx.triangle_edges = unflatten<int32_t, 3>(t.read_int32("edges", 3));
  cx.triangle_cofaces = unflatten<int32_t, 2>(t.read_int32("cofaces", 2));
  const size_t nt = cx.triangles.size();
  require_rows(path, "triangles/shift", cx.triangle_shift.size(), nt);
  require_rows(path, "triangles/in_alpha", cx.triangle_in_alpha.size(), nt);
  require_rows(path, "triangles/edges", cx.triangle_edges.size(), nt);
  require_rows(path, "triangles/cofaces", cx.triangle_cofaces.size(), nt);

  h5::Group k = f.open_group("tetrahedra");
  cx.tetrahedra = unflatten<int32_t, 4>(k.read_int32("vertices", 4));
  cx.tetrahedron_shift = unflatten<int8_t, 4>(k.read_int8("shift", 4));
  cx.tetrahedron_in_alpha = k.read_uint8("in_alpha");
  cx.tetrahedron_triangles = unflatten<int32_t, 4>(k.read_int32("triangles", 4));
  const size_t nk = cx.tetrahedra.size();
  require_rows(path, "tetrahedra/shift", cx.tetrahedron_shift.size(), nk);
  require_rows(path, "tetrahedra/in_alpha", cx.tetrahedron_in_alpha.size(), nk);
  require_rows(path, "tetrahedra/triangles", cx.tetrahedron_triangles.size(), nk);

  // Index ranges: a corrupt file must not make later stages read out of bounds.
  auto in_range = [&](int64_t i, size_t n, bool allow_outside) {
    return (i >= 0 && size_t(i) < n) || (allow_outside && i == kOutside);
  };
  for (const auto& a : cx.edges)
    for (int32_t i : a)
      if (!in_range(i, nv, false)) throw InputError(path + ": edge vertex index out of range");
  for (size_t i = 0; i < nt; ++i) {
    for (int32_t j : cx.triangles[i])
      if (!in_range(j, nv, false)) throw InputError(path + ": triangle vertex index out of range");
    for (int32_t j : cx.triangle_edges[i])
      if (!in_range(j, cx.edges.size(), false))
        throw InputError(path + ": triangle edge index out of range");
    for (int32_t j : cx.triangle_cofaces[i])
      if (!in_range(j, nk, true)) throw InputError(path + ": triangle coface index out of range");
  }
  for (size_t i = 0; i < nk; ++i) {
    for (int32_t j : cx.tetrahedra[i])
      if (!in_range(j, nv, false))
        throw InputError(path + ": tetrahedron vertex index out of range");
    for (int32_t j : cx.tetrahedron_triangles[i])
      if (!in_range(j, nt, false))
        throw InputError(path + ": tetrahedron triangle index out of range");
  }

  c.geometry = read_geometry(f);
  Provenance p = read_provenance(f);
  c.parameters = p.parameters;
  c.samples_content_sha256 = c.parameters["samples_content_sha256"];
  c.parameters.erase("samples_content_sha256");
  c.parameters.erase("complex_content_sha256");
  c.threads = p.threads;
  c.ebcs_version = p.version;
  c.timings = read_timings(f);
  if (!(cx.theta_scale > 0) || !(cx.period > 0))
    throw InputError(path + ": non-positive theta scale or period");
  return c;
}

}  // namespace ebcs
