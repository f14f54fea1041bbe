// The stage files read through the library's own readers, which check the format, its
// version, the checksums and the completeness marker (a file a killed writer left is refused
// with the reader's message): every Python reader of a stage file goes through these
// (ebcs.read_samples, ..., and the renderer through ebcs.stage_files).
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <array>
#include <cmath>

#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/samples_file.h"
#include "common/io/verify_file.h"
#include "pipelines/python/bindings.h"
#include "common/sampling/sample_columns.h"
#include "pipelines/python/records.h"

namespace py = pybind11;

namespace ebcs::python {
namespace {

py::dict geometry_dict(const EmbeddedGeometry& g) {
  py::dict d;
  d["part_wkt"] = g.part_wkt;
  d["gripper_wkt"] = g.gripper_wkt;
  d["part_file"] = g.part_file;
  d["gripper_file"] = g.gripper_file;
  d["part_file_sha256"] = g.part_file_sha256;
  d["gripper_file_sha256"] = g.gripper_file_sha256;
  d["part_sha256"] = g.part_sha256;
  d["gripper_sha256"] = g.gripper_sha256;
  d["rotation_center"] = py::make_tuple(g.rotation_center.x, g.rotation_center.y);
  d["rho"] = g.rho;
  return d;
}

py::dict samples_dict(const SampleSet& s) {
  py::dict d;
  d["format"] = kSamplesFormat;
  d["version"] = kSamplesFormatVersion;
  // The per-sample columns of the table (common/sampling/sample_columns.h); the poses as x, y
  // and theta.
  for_each_field(sample_columns(), [&](const auto& c) {
    if constexpr (std::is_same_v<std::decay_t<decltype(c)>, SamplePoseColumns>) {
      d["x"] = vector_array(s.*c.x);
      d["y"] = vector_array(s.*c.y);
      d["theta"] = vector_array(s.*c.theta);
    } else {
      d[c.name] = vector_array(s.*c.member);
    }
  });
  d["parameters"] = sampling_parameter_text(s);
  d["geometry"] = geometry_dict(s.geometry);
  d["box"] = py::make_tuple(s.box.xmin, s.box.ymin, s.box.xmax, s.box.ymax);
  d["attempts"] = s.attempts;
  d["acceptance_rate"] = s.acceptance_rate;
  d["threads"] = s.threads;
  d["ebcs_version"] = s.ebcs_version;
  d["timings"] = s.timings;
  d["content_sha256"] = samples_content_sha256(s);
  return d;
}

py::dict complex_dict(const ComplexFile& f) {
  const Complex& c = f.complex;
  py::dict d;
  d["format"] = kComplexFormat;
  d["version"] = kComplexFormatVersion;
  d["vertex_position"] = rows_array(c.vertex_position);
  d["vertex_radius"] = vector_array(c.vertex_radius);
  d["vertex_sample"] = vector_array(c.vertex_sample);
  d["edges"] = rows_array(c.edges);
  d["edge_shift"] = rows_array(c.edge_shift);
  d["triangles"] = rows_array(c.triangles);
  d["triangle_shift"] = rows_array(c.triangle_shift);
  d["tetrahedra"] = rows_array(c.tetrahedra);
  d["tetrahedron_shift"] = rows_array(c.tetrahedron_shift);
  d["triangle_edges"] = rows_array(c.triangle_edges);
  d["tetrahedron_triangles"] = rows_array(c.tetrahedron_triangles);
  d["triangle_cofaces"] = rows_array(c.triangle_cofaces);
  d["theta_scale"] = c.theta_scale;
  d["period"] = c.period;
  d["vertex_in_alpha"] = vector_array(c.vertex_in_alpha);
  d["edge_in_alpha"] = vector_array(c.edge_in_alpha);
  d["triangle_in_alpha"] = vector_array(c.triangle_in_alpha);
  d["tetrahedron_in_alpha"] = vector_array(c.tetrahedron_in_alpha);
  d["geometry"] = geometry_dict(f.geometry);
  d["parameters"] = f.parameters;
  d["samples_content_sha256"] = f.samples_content_sha256;
  d["threads"] = f.threads;
  d["ebcs_version"] = f.ebcs_version;
  d["timings"] = f.timings;
  d["content_sha256"] = complex_content_sha256(f);
  return d;
}

py::dict filtration_dict(const FiltrationFile& f) {
  py::dict d;
  d["format"] = kFiltrationFormat;
  d["version"] = kFiltrationFormatVersion;
  py::list dirs;
  for (const Filtration& x : f.directions) {
    py::dict e;
    e["angle_deg"] = x.angle_deg;
    e["force"] = x.force;
    py::list values;
    for (int k = 0; k < 4; ++k) values.append(vector_array(x.value[k]));
    e["value"] = values;
    e["order"] = vector_array(x.order);
    dirs.append(e);
  }
  d["directions"] = dirs;
  d["ebcs_version"] = f.ebcs_version;
  d["timings"] = f.timings;
  return d;
}

py::dict cages_dict(const CagesFile& f) {
  py::dict d;
  d["format"] = kCagesFormat;
  d["version"] = kCagesFormatVersion;
  py::list dirs;
  for (const DirectionCages& x : f.directions) dirs.append(direction_cages_dict(x));
  d["directions"] = dirs;
  d["parameters"] = f.parameters;
  d["filtration_content_sha256"] = f.filtration_content_sha256;
  d["threads"] = f.threads;
  d["ebcs_version"] = f.ebcs_version;
  d["timings"] = f.timings;
  d["content_sha256"] = cages_content_sha256(f);
  return d;
}

py::dict verify_dict(const VerifyFile& f) {
  py::dict d;
  d["format"] = kVerifyFormat;
  d["version"] = kVerifyFormatVersion;
  py::list dirs;
  for (const VerifiedDirection& x : f.directions) dirs.append(verified_direction_dict(x));
  d["directions"] = dirs;
  d["parameters"] = f.parameters;
  d["tolerance"] = f.tolerance;
  d["threads"] = f.threads;
  d["ebcs_version"] = f.ebcs_version;
  d["timings"] = f.timings;
  return d;
}

// Reads with the GIL released (a large complex takes a while), then converts with it held.
template <class Read, class Convert>
auto reader(Read read, Convert convert) {
  return [read, convert](const std::string& path) {
    decltype(read(path)) file;
    {
      py::gil_scoped_release release;
      file = read(path);
    }
    return convert(file);
  };
}

}  // namespace

void register_readers(py::module_& m) {
  m.def("read_samples", reader([](const std::string& p) { return read_samples(p); }, samples_dict),
        py::arg("path"));
  m.def("read_complex", reader([](const std::string& p) { return read_complex(p); }, complex_dict),
        py::arg("path"));
  m.def("read_filtration",
        reader([](const std::string& p) { return read_filtration(p); }, filtration_dict),
        py::arg("path"));
  m.def("read_cages", reader([](const std::string& p) { return read_cages(p); }, cages_dict),
        py::arg("path"));
  m.def("read_verify", reader([](const std::string& p) { return read_verify(p); }, verify_dict),
        py::arg("path"));
}

}  // namespace ebcs::python
