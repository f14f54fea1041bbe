// read_shape_file: WKT text, or a triangle mesh (.obj/.off/.stl) flattened to its silhouette in
// the xy plane (the exact union of the projected faces, CGAL Boolean set operations on Epeck).
#include "common/geometry/cgal_kernel.h"
#include "common/geometry/straight_vertices_cgal.h"
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/STL.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"
#include "common/util/input_file.h"

namespace ebcs {
namespace {

using Epick = ebcs::cgal::Epick;
using Epeck = ebcs::cgal::Epeck;
using EPoint = Epeck::Point_2;
using EPolygon = CGAL::Polygon_2<Epeck>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<Epeck>;

std::string lower_extension(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

Ring to_ring(const std::vector<EPoint>& pts) {
  Ring r;
  r.reserve(pts.size());
  for (const EPoint& p : pts) {
    Vec2 v{CGAL::to_double(p.x()), CGAL::to_double(p.y())};
    if (r.empty() || r.back().x != v.x || r.back().y != v.y) r.push_back(v);
  }
  return r;
}

template <class Iter>
std::vector<EPoint> points_of(Iter b, Iter e) {
  return std::vector<EPoint>(b, e);
}

struct XyLess {
  bool operator()(const EPoint& a, const EPoint& b) const {
    return CGAL::compare_xy(a, b) == CGAL::SMALLER;
  }
};

// A boundary of CGAL's Boolean operations may pass through a vertex twice (regions touching
// at a point). Splits such a closed walk into simple closed cycles at its repeated vertices.
std::vector<std::vector<EPoint>> split_at_repeated_vertices(const std::vector<EPoint>& walk) {
  std::vector<std::vector<EPoint>> cycles;
  std::vector<EPoint> stack;
  std::map<EPoint, size_t, XyLess> where;  // point -> index in stack
  for (const EPoint& p : walk) {
    auto it = where.find(p);
    if (it == where.end()) {
      where.emplace(p, stack.size());
      stack.push_back(p);
      continue;
    }
    // stack[it->second] == p: the vertices after it close a cycle through p.
    const size_t k = it->second;
    std::vector<EPoint> cycle(stack.begin() + long(k), stack.end());
    for (size_t j = k + 1; j < stack.size(); ++j) where.erase(stack[j]);
    stack.resize(k + 1);
    if (cycle.size() >= 3) cycles.push_back(std::move(cycle));
  }
  if (stack.size() >= 3) cycles.push_back(std::move(stack));
  return cycles;
}

// A text mesh that starts with a UTF-8 byte order mark: CGAL's readers would take the mark for
// part of the first keyword, so the text after it is read from memory with the reader for the
// extension (STL only when it is the ASCII kind, "solid ...": a binary STL starts with an
// arbitrary 80-byte header, which is left alone).
bool read_mesh_text(std::string text, const std::string& ext, std::vector<Epick::Point_3>& points,
                    std::vector<std::vector<std::size_t>>& faces) {
  std::istringstream in(text);
  const auto np = CGAL::parameters::verbose(false);
  if (ext == "obj") return CGAL::IO::read_OBJ(in, points, faces, np);
  if (ext == "off") return CGAL::IO::read_OFF(in, points, faces, np);
  CGAL::IO::set_mode(in, CGAL::IO::ASCII);
  return CGAL::IO::read_STL(in, points, faces, np.use_binary_mode(false));
}

Shape read_mesh(const std::string& path, const std::string& ext, const std::string& kind) {
  std::string text = read_input_file(path, kind);  // refuses folders and FIFOs, never blocks
  const bool bom = strip_utf8_bom(text) && (ext != "stl" || text.compare(0, 5, "solid") == 0);
  std::vector<Epick::Point_3> points;
  std::vector<std::vector<std::size_t>> faces;
  bool ok = false;
  try {
    if (bom)
      ok = read_mesh_text(std::move(text), ext, points, faces);
    else
      ok = CGAL::IO::read_polygon_soup(path, points, faces, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot read mesh: " + e.what());
  }
  if (!ok && faces.empty())
    throw InputError(path +
                     ": cannot read mesh: no triangles (no faces found; the file is "
                     "empty, has only vertices, or is malformed)");
  if (!ok) throw InputError(path + ": cannot read mesh (malformed or unsupported file)");

  // Projected faces: simple faces as they are, others fanned into triangles; degenerate
  // (edge-on) pieces contribute no area and are dropped.
  std::vector<EPolygon> pieces;
  size_t triangles = 0;
  for (const auto& f : faces) {
    std::vector<EPoint> proj;
    proj.reserve(f.size());
    for (std::size_t idx : f) {
      if (idx >= points.size())
        throw InputError(path + ": cannot read mesh: face refers to vertex " +
                         std::to_string(idx + 1) + " of " + std::to_string(points.size()));
      proj.emplace_back(points[idx].x(), points[idx].y());
    }
    if (proj.size() < 3) continue;
    triangles += proj.size() - 2;
    std::vector<EPoint> ring = cgal::without_straight_vertices(proj);
    if (ring.size() >= 3) {
      EPolygon poly(ring.begin(), ring.end());
      if (poly.is_simple()) {
        if (poly.orientation() == CGAL::CLOCKWISE) poly.reverse_orientation();
        pieces.push_back(std::move(poly));
        continue;
      }
    }
    for (size_t k = 1; k + 1 < proj.size(); ++k) {
      CGAL::Orientation o = CGAL::orientation(proj[0], proj[k], proj[k + 1]);
      if (o == CGAL::COLLINEAR) continue;
      EPolygon tri;
      tri.push_back(proj[0]);
      if (o == CGAL::COUNTERCLOCKWISE) {
        tri.push_back(proj[k]);
        tri.push_back(proj[k + 1]);
      } else {
        tri.push_back(proj[k + 1]);
        tri.push_back(proj[k]);
      }
      pieces.push_back(std::move(tri));
    }
  }
  if (triangles == 0) throw InputError(path + ": mesh has no triangles (no faces were read)");
  if (pieces.empty())
    throw InputError(path +
                     ": mesh has zero area seen from above: every triangle is degenerate "
                     "after projection onto the xy plane");

  CGAL::Polygon_set_2<Epeck> silhouette;
  silhouette.join(pieces.begin(), pieces.end());
  std::vector<EPolygonWithHoles> out;
  silhouette.polygons_with_holes(std::back_inserter(out));

  Shape shape;
  for (const EPolygonWithHoles& pwh : out) {
    if (pwh.is_unbounded()) continue;
    // Outer boundary: counter-clockwise cycles are outlines, clockwise ones holes that touch
    // the outline at a vertex (kept, so that validation names the problem).
    std::vector<Polygon> outlines;
    std::vector<Ring> holes;
    for (auto& cycle : split_at_repeated_vertices(cgal::without_straight_vertices(points_of(
             pwh.outer_boundary().vertices_begin(), pwh.outer_boundary().vertices_end())))) {
      std::vector<EPoint> ring = cgal::without_straight_vertices(cycle);
      if (ring.size() < 3) continue;
      if (EPolygon(ring.begin(), ring.end()).orientation() == CGAL::COUNTERCLOCKWISE)
        outlines.push_back({to_ring(ring), {}});
      else
        holes.push_back(to_ring(ring));
    }
    for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h)
      for (auto& cycle : split_at_repeated_vertices(cgal::without_straight_vertices(
               points_of(h->vertices_begin(), h->vertices_end())))) {
        std::vector<EPoint> ring = cgal::without_straight_vertices(cycle);
        if (ring.size() >= 3) holes.push_back(to_ring(ring));
      }
    if (outlines.empty()) continue;
    // Each hole goes to the outline that contains it (the first one if none is found: then
    // validation reports it as lying outside).
    for (Ring& hole : holes) {
      size_t target = 0;
      for (size_t k = 0; k < outlines.size() && outlines.size() > 1; ++k) {
        std::vector<EPoint> pts;
        for (const Vec2& v : outlines[k].outer) pts.emplace_back(v.x, v.y);
        bool inside = false;
        for (const Vec2& v : hole)
          if (CGAL::bounded_side_2(pts.begin(), pts.end(), EPoint(v.x, v.y), Epeck()) ==
              CGAL::ON_BOUNDED_SIDE) {
            inside = true;
            break;
          }
        if (inside) {
          target = k;
          break;
        }
      }
      outlines[target].holes.push_back(std::move(hole));
    }
    for (Polygon& p : outlines) shape.polygons.push_back(std::move(p));
  }
  validate_and_orient(shape, path);
  return shape;
}

}  // namespace

Shape read_shape_file(const std::string& path, const std::string& kind) {
  const std::string ext = lower_extension(path);
  if (ext == "obj" || ext == "off" || ext == "stl") return read_mesh(path, ext, kind);
  std::string text = read_input_file(path, kind);
  strip_utf8_bom(text);  // an editor's byte order mark is not part of the WKT
  Shape shape;
  if (ext == "wkt" || ext == "txt") {
    shape = parse_wkt(text, path);
  } else {
    try {
      shape = parse_wkt(text, path);
    } catch (const InputError& e) {
      const std::string what = e.what();
      if (what.find(": not WKT") == std::string::npos) throw;
      throw InputError(path + ": unrecognised file type (extension '" + ext +
                       "'; expected .wkt, .obj, .off or .stl) and the text is not WKT either (" +
                       what.substr(path.size() + 2) + ")");
    }
  }
  validate_and_orient(shape, path);
  return shape;
}

}  // namespace ebcs
