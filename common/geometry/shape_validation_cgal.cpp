// Validation and orientation of shapes with exact predicates (CGAL Epick).
#include "common/geometry/cgal_kernel.h"
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {

using K = ebcs::cgal::Epick;
using P2 = K::Point_2;
using S2 = K::Segment_2;

P2 pt(Vec2 v) { return P2(v.x, v.y); }
bool same(Vec2 a, Vec2 b) { return a.x == b.x && a.y == b.y; }

std::string ring_name(size_t poly, int ring, size_t npolys) {
  std::string s = npolys > 1 ? "polygon " + std::to_string(poly + 1) + ", " : std::string();
  return s + (ring < 0 ? "outer ring" : "hole " + std::to_string(ring + 1));
}

// Drops consecutive duplicates and the repeated closing vertex.
void dedup(Ring& r) {
  Ring out;
  out.reserve(r.size());
  for (const Vec2& p : r)
    if (out.empty() || !same(out.back(), p)) out.push_back(p);
  while (out.size() > 1 && same(out.front(), out.back())) out.pop_back();
  r.swap(out);
}

size_t distinct_count(const Ring& r) {
  std::vector<std::pair<double, double>> v;
  v.reserve(r.size());
  for (const Vec2& p : r) v.emplace_back(p.x, p.y);
  std::sort(v.begin(), v.end());
  return size_t(std::unique(v.begin(), v.end()) - v.begin());
}

bool all_collinear(const Ring& r) {
  // r has >= 3 distinct vertices: find one not equal to r[0], then test the others.
  size_t j = 1;
  while (j < r.size() && same(r[j], r[0])) ++j;
  for (size_t k = 1; k < r.size(); ++k)
    if (CGAL::orientation(pt(r[0]), pt(r[j]), pt(r[k])) != CGAL::COLLINEAR) return false;
  return true;
}

// Orientation of a simple ring, exactly: the turn at its lexicographically smallest vertex.
CGAL::Orientation ring_orientation(const Ring& r) {
  size_t m = 0;
  for (size_t i = 1; i < r.size(); ++i)
    if (r[i].x < r[m].x || (r[i].x == r[m].x && r[i].y < r[m].y)) m = i;
  const size_t n = r.size();
  return CGAL::orientation(pt(r[(m + n - 1) % n]), pt(r[m]), pt(r[(m + 1) % n]));
}

struct Edge {
  int ring;      // -1 outer, k hole k
  size_t index;  // edge from vertex index to index+1 (mod n)
  size_t n;      // vertex count of its ring
  P2 a, b;
  double xmin, xmax, ymin, ymax;
};

// Checks every pair of edges of a polygon (outer ring and holes) with a sweep over x.
void check_intersections(const Polygon& poly, size_t pi, size_t npolys, const std::string& source) {
  std::vector<Edge> edges;
  auto add_ring = [&](const Ring& r, int id) {
    for (size_t i = 0; i < r.size(); ++i) {
      Vec2 a = r[i], b = r[(i + 1) % r.size()];
      edges.push_back({id, i, r.size(), pt(a), pt(b), std::min(a.x, b.x), std::max(a.x, b.x),
                       std::min(a.y, b.y), std::max(a.y, b.y)});
    }
  };
  add_ring(poly.outer, -1);
  for (size_t h = 0; h < poly.holes.size(); ++h) add_ring(poly.holes[h], int(h));
  std::sort(edges.begin(), edges.end(),
            [](const Edge& e, const Edge& f) { return e.xmin < f.xmin; });
  for (size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    for (size_t j = i + 1; j < edges.size() && edges[j].xmin <= e.xmax; ++j) {
      const Edge& f = edges[j];
      if (f.ymin > e.ymax || e.ymin > f.ymax) continue;
      if (e.ring == f.ring) {
        const size_t n = e.n;
        const bool f_after_e = f.index == (e.index + 1) % n;
        const bool e_after_f = e.index == (f.index + 1) % n;
        if (f_after_e || e_after_f) {
          // Adjacent edges share one vertex; they are bad only if they fold back onto
          // each other (collinear and overlapping). A triangle's edges are all adjacent.
          const Edge& first = f_after_e ? e : f;
          const Edge& second = f_after_e ? f : e;
          const P2& u = first.a;
          const P2& v = first.b;  // == second.a
          const P2& w = second.b;
          bool fold = CGAL::orientation(u, v, w) == CGAL::COLLINEAR &&
                      !CGAL::collinear_are_ordered_along_line(u, v, w);
          if (fold)
            throw InputError(source + ": self-intersecting ring (" + ring_name(pi, e.ring, npolys) +
                             ": adjacent edges " + std::to_string(first.index + 1) + " and " +
                             std::to_string(second.index + 1) +
                             " overlap, the boundary "
                             "doubles back)");
          continue;
        }
        if (CGAL::do_intersect(S2(e.a, e.b), S2(f.a, f.b)))
          throw InputError(source + ": self-intersecting ring (" + ring_name(pi, e.ring, npolys) +
                           ": edges " + std::to_string(std::min(e.index, f.index) + 1) + " and " +
                           std::to_string(std::max(e.index, f.index) + 1) + " cross or touch)");
      } else if (CGAL::do_intersect(S2(e.a, e.b), S2(f.a, f.b))) {
        const Edge& lo = e.ring < f.ring ? e : f;
        const Edge& hi = e.ring < f.ring ? f : e;
        if (lo.ring < 0)
          throw InputError(source + ": " + ring_name(pi, hi.ring, npolys) +
                           " crosses or touches its outer ring (holes must lie strictly inside)");
        throw InputError(source + ": " + ring_name(pi, lo.ring, npolys) + " and hole " +
                         std::to_string(hi.ring + 1) + " cross or touch each other");
      }
    }
  }
}

bool strictly_inside(const Ring& container, Vec2 p) {
  std::vector<P2> pts;
  pts.reserve(container.size());
  for (const Vec2& v : container) pts.push_back(pt(v));
  return CGAL::bounded_side_2(pts.begin(), pts.end(), pt(p), K()) == CGAL::ON_BOUNDED_SIDE;
}

void check_ring(Ring& r, size_t pi, int ri, size_t npolys, const std::string& source) {
  for (const Vec2& p : r)
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      throw InputError(source + ": non-finite coordinate in " + ring_name(pi, ri, npolys));
  dedup(r);
  if (distinct_count(r) < 3)
    throw InputError(source + ": " + ring_name(pi, ri, npolys) +
                     " has fewer than 3 distinct vertices");
  if (all_collinear(r))
    throw InputError(source + ": " + ring_name(pi, ri, npolys) +
                     " has zero area (all its vertices are collinear)");
}

}  // namespace

void validate_and_orient(Shape& shape, const std::string& source) {
  if (shape.polygons.empty())
    throw InputError(source + ": empty geometry: a part or gripper needs at least one polygon");
  const size_t np = shape.polygons.size();
  for (size_t pi = 0; pi < np; ++pi) {
    Polygon& poly = shape.polygons[pi];
    check_ring(poly.outer, pi, -1, np, source);
    for (size_t h = 0; h < poly.holes.size(); ++h)
      check_ring(poly.holes[h], pi, int(h), np, source);
    check_intersections(poly, pi, np, source);
    // No boundaries meet, so one vertex decides containment of a whole ring.
    for (size_t h = 0; h < poly.holes.size(); ++h) {
      if (!strictly_inside(poly.outer, poly.holes[h][0]))
        throw InputError(source + ": " + ring_name(pi, int(h), np) +
                         " lies outside its outer ring");
      for (size_t g = 0; g < poly.holes.size(); ++g)
        if (g != h && strictly_inside(poly.holes[g], poly.holes[h][0]))
          throw InputError(source + ": " + ring_name(pi, int(h), np) + " lies inside hole " +
                           std::to_string(g + 1) + " (nested holes are not allowed)");
    }
    // Reversed about the first vertex: a WKT ring repeats its first vertex last, so writing it
    // the other way round keeps the same first vertex, and reversing the rest gives back the
    // very ring (and canonical WKT) of the other orientation; a plain reverse would start it
    // at another vertex, hence another part hash, decomposition and cage list.
    auto reverse_after_first = [](Ring& r) { std::reverse(r.begin() + 1, r.end()); };
    if (ring_orientation(poly.outer) == CGAL::CLOCKWISE) reverse_after_first(poly.outer);
    for (Ring& h : poly.holes)
      if (ring_orientation(h) == CGAL::COUNTERCLOCKWISE) reverse_after_first(h);
  }
}

}  // namespace ebcs
