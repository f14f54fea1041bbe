// Shapes from WKT text, shape files and coordinate rings, validated exactly as the
// executables validate their input files (validate_and_orient), and their canonical WKT: what a
// run embeds and hashes, so the same shape from any source is the same input.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "common/geometry/gripper_generator.h"
#include "common/geometry/shape_io.h"
#include "common/util/sha256.h"
#include "common/util/errors.h"
#include "pipelines/python/bindings.h"

namespace py = pybind11;

namespace ebcs::python {
namespace {

Ring ring_from_array(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                     const std::string& source, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw InputError(source + ": " + what + " must be an array of (x, y) rows, shape (n, 2)");
  Ring r;
  const auto v = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) r.push_back({v(i, 0), v(i, 1)});
  // A closed ring (the first vertex repeated last, as WKT and shapely write it) is the ring.
  if (r.size() > 1 && r.front().x == r.back().x && r.front().y == r.back().y) r.pop_back();
  return r;
}

py::array_t<double> ring_array(const Ring& r) {
  py::array_t<double> a({py::ssize_t(r.size()), py::ssize_t(2)});
  auto v = a.mutable_unchecked<2>();
  for (size_t i = 0; i < r.size(); ++i) {
    v(py::ssize_t(i), 0) = r[i].x;
    v(py::ssize_t(i), 1) = r[i].y;
  }
  return a;
}

}  // namespace

void register_shapes(py::module_& m) {
  py::class_<Shape>(m, "ShapeData", "A validated shape (the package's ebcs.Shape holds one)")
      .def_property_readonly("wkt", [](const Shape& s) { return to_wkt(s); })
      .def_property_readonly("sha256", [](const Shape& s) { return sha256_hex(to_wkt(s)); })
      .def_property_readonly("polygons", [](const Shape& s) {
        py::list out;
        for (const Polygon& p : s.polygons) {
          py::list holes;
          for (const Ring& h : p.holes) holes.append(ring_array(h));
          out.append(py::make_tuple(ring_array(p.outer), holes));
        }
        return out;
      });
  m.def("parse_wkt", [](const std::string& text, const std::string& source) {
        Shape s = parse_wkt(text, source);
        validate_and_orient(s, source);
        return s;
      }, py::arg("text"), py::arg("source"));
  m.def("read_shape_file", [](const std::string& path, const std::string& kind) {
        py::gil_scoped_release release;
        return read_shape_file(path, kind);
      }, py::arg("path"), py::arg("kind") = "shape file");
  // polygons: [(exterior (n, 2), [hole (k, 2), ...]), ...]
  m.def("shape_from_rings", [](const py::list& polygons, const std::string& source) {
        Shape s;
        size_t i = 0;
        for (const py::handle& item : polygons) {
          ++i;
          const std::string where = "polygon " + std::to_string(i);
          auto t = item.cast<py::tuple>();
          if (t.size() != 2) throw InputError(source + ": " + where + ": needs (exterior, holes)");
          Polygon p;
          p.outer = ring_from_array(t[0].cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(),
                                    source, where + "'s exterior");
          size_t k = 0;
          for (const py::handle& h : t[1].cast<py::list>())
            p.holes.push_back(ring_from_array(
                h.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>(), source,
                where + "'s hole " + std::to_string(++k)));
          s.polygons.push_back(std::move(p));
        }
        validate_and_orient(s, source);
        return s;
      }, py::arg("polygons"), py::arg("source"));
  // The parametric grippers of ebcs-gripper (common/geometry/gripper_generator.h); a bad
  // parameter raises ValueError (std::invalid_argument) naming it.
  m.def("parallel_jaw", &parallel_jaw, py::arg("jaw_width"), py::arg("jaw_height"),
        py::arg("opening"));
  m.def("disc_fingers",
        [](double radius, const std::vector<std::pair<double, double>>& centres, int segments) {
          std::vector<Vec2> c;
          for (const auto& [x, y] : centres) c.push_back({x, y});
          return disc_fingers(radius, c, segments);
        },
        py::arg("radius"), py::arg("centres"), py::arg("segments") = kDefaultDiscSegments);
  m.def("ring_centres", [](int n, double ring_radius, double phase_deg) {
        std::vector<std::pair<double, double>> out;
        for (const Vec2& v : ring_centres(n, ring_radius, phase_deg)) out.emplace_back(v.x, v.y);
        return out;
      }, py::arg("n"), py::arg("ring_radius"), py::arg("phase_deg") = 0.0);
  m.attr("DEFAULT_DISC_SEGMENTS") = kDefaultDiscSegments;
}

}  // namespace ebcs::python
