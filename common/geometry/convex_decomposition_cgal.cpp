// Convex decomposition: constrained Delaunay triangulation of each polygon (holes excluded by
// nesting level), then Hertel-Mehlhorn greedy merging: a diagonal between two pieces is
// removed when both of its endpoints stay convex in the union. The result has at most four
// times the minimum number of convex pieces. Also prepare_shape.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include "common/geometry/cgal_kernel.h"
#include "common/geometry/straight_vertices_cgal.h"
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <deque>
#include <numeric>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {

using K = ebcs::cgal::Epick;
struct FaceInfo {
  int nesting = -1;
  int id = -1;
  bool inside() const { return nesting % 2 == 1; }
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT =
    CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;
using Face_handle = CDT::Face_handle;

// Flood fill from `start`, never crossing constraints; constrained edges met go to `border`.
void mark_component(CDT& cdt, Face_handle start, int level, std::deque<CDT::Edge>& border) {
  if (start->info().nesting != -1) return;
  std::deque<Face_handle> queue{start};
  while (!queue.empty()) {
    Face_handle f = queue.front();
    queue.pop_front();
    if (f->info().nesting != -1) continue;
    f->info().nesting = level;
    for (int i = 0; i < 3; ++i) {
      Face_handle n = f->neighbor(i);
      if (n->info().nesting != -1) continue;
      if (cdt.is_constrained(CDT::Edge(f, i)))
        border.emplace_back(f, i);
      else
        queue.push_back(n);
    }
  }
}

void mark_nesting(CDT& cdt) {
  std::deque<CDT::Edge> border;
  mark_component(cdt, cdt.infinite_face(), 0, border);
  while (!border.empty()) {
    CDT::Edge e = border.front();
    border.pop_front();
    Face_handle n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) mark_component(cdt, n, e.first->info().nesting + 1, border);
  }
}

K::Point_2 kp(Vec2 v) { return K::Point_2(v.x, v.y); }

bool not_reflex(Vec2 a, Vec2 b, Vec2 c) {
  return CGAL::orientation(kp(a), kp(b), kp(c)) != CGAL::RIGHT_TURN;
}

// Removes vertices lying exactly on the segment between their neighbours (a convex piece's
// ring: the same as the outline's simplification, which also drops repeats).
std::vector<Vec2> drop_collinear(const std::vector<Vec2>& v) {
  std::vector<K::Point_2> pts;
  pts.reserve(v.size());
  for (const Vec2& p : v) pts.push_back(kp(p));
  std::vector<Vec2> out;
  for (const K::Point_2& p : cgal::without_straight_vertices(pts)) out.push_back({p.x(), p.y()});
  return out;
}

// The ring as points, without its straight vertices (straight_vertices_cgal.h; a validated
// ring has no folds, so a collinear vertex lies between its neighbours). The same point set:
// a CAD export that cuts an edge into many pieces is the polygon without the cuts, whose
// triangulation merges into fewer, larger convex pieces (a straight vertex is a corner of the
// triangulation, where the merges leave many small pieces, and so smaller balls).
std::vector<K::Point_2> without_straight_vertices(const Ring& r) {
  std::vector<K::Point_2> pts;
  pts.reserve(r.size());
  for (const Vec2& v : r) pts.push_back(kp(v));
  return cgal::without_straight_vertices(pts);
}

// Polygons of at most this many vertices (every ring's, straight ones left out) are
// triangulated as before, ring by ring along the outline; larger ones at once (see below).
// Every bundled part, gripper and scene has at most 97 a ring.
constexpr std::size_t kPolylineInsertionMax = 256;

void decompose_polygon(const Polygon& poly, std::vector<ConvexPiece>& result) {
  CDT cdt;
  std::vector<std::vector<K::Point_2>> rings;
  rings.push_back(without_straight_vertices(poly.outer));
  for (const Ring& h : poly.holes) rings.push_back(without_straight_vertices(h));
  std::size_t vertices = 0;
  for (const auto& r : rings) vertices += r.size();
  try {
    if (vertices <= kPolylineInsertionMax) {
      // Each ring as a closed polyline, point after point along the outline, as every
      // decomposition before: the pieces' order follows the triangulation's faces, which
      // follow how it was built, and the checker's results follow that order bit for bit.
      for (const auto& r : rings) cdt.insert_constraint(r.begin(), r.end(), /*close=*/true);
    } else {
      // All points at once (CGAL sorts them along a space-filling curve), then the segments
      // between their vertices. Point after point along a long outline flipped much of the
      // triangulation again at every new segment: for a part of 8,000 vertices on shallow
      // arcs (scripts/bench_part_size.py) reading the part took 60 ms, and 23 ms this way.
      // The pieces are the same wherever no four points are cocircular (the constrained
      // Delaunay triangulation is unique then); their order, and so the samples, can differ
      // from the polyline's.
      std::vector<K::Point_2> points;
      std::vector<std::pair<std::size_t, std::size_t>> segments;
      for (const auto& r : rings) {
        const std::size_t base = points.size(), n = r.size();
        points.insert(points.end(), r.begin(), r.end());
        for (std::size_t i = 0; i < n; ++i) segments.emplace_back(base + i, base + (i + 1) % n);
      }
      cdt.insert_constraints(points.begin(), points.end(), segments.begin(), segments.end());
    }
  } catch (const CDT::Intersection_of_constraints_exception&) {
    throw InputError(
        "convex decomposition: the polygon's boundaries intersect (the shape was "
        "not validated)");
  }
  if (cdt.dimension() < 2) return;
  mark_nesting(cdt);

  std::vector<Vec2> pts;
  for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v) {
    v->info() = int(pts.size());
    pts.push_back({v->point().x(), v->point().y()});
  }
  std::vector<std::vector<int>> pieces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->info().inside()) continue;
    f->info().id = int(pieces.size());
    pieces.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  }
  struct Diagonal {
    int a, b, fa, fb;
  };
  std::vector<Diagonal> diagonals;
  for (auto e = cdt.finite_edges_begin(); e != cdt.finite_edges_end(); ++e) {
    Face_handle f = e->first, n = f->neighbor(e->second);
    if (!f->info().inside() || !n->info().inside() || cdt.is_constrained(*e)) continue;
    diagonals.push_back({f->vertex(CDT::cw(e->second))->info(),
                         f->vertex(CDT::ccw(e->second))->info(), f->info().id, n->info().id});
  }

  // Canonical merge order (the CDT's face and edge iteration order depends on memory
  // layout): the most convex merge of the two initial triangles first (the smaller of the
  // two new corner angles' sines, so merges that would leave a corner straight or nearly
  // reflex wait until the others are done), then by vertex ids.
  auto third = [&](int face, int a, int b) {
    for (int v : pieces[face])
      if (v != a && v != b) return v;
    return a;
  };
  auto turn = [&](const Vec2& p, const Vec2& q, const Vec2& r) {  // sine of the turn at q
    const Vec2 u = q - p, w = r - q;
    const double n = std::hypot(u.x, u.y) * std::hypot(w.x, w.y);
    return n > 0 ? cross(u, w) / n : 0.0;
  };
  std::vector<double> margin(diagonals.size());
  for (size_t k = 0; k < diagonals.size(); ++k) {
    const Diagonal& d = diagonals[k];
    const Vec2 A = pts[d.a], B = pts[d.b];
    const Vec2 X = pts[third(d.fa, d.a, d.b)], Y = pts[third(d.fb, d.a, d.b)];
    // |sine| of the merged quadrilateral's corners at A and B: near 0 means a straight (or
    // barely bent) corner. Reflex merges are refused below whatever their rank.
    const double at_a = std::fabs(turn(X, A, Y)), at_b = std::fabs(turn(X, B, Y));
    margin[k] = std::min(at_a, at_b);
  }
  std::vector<size_t> order(diagonals.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(order.begin(), order.end(), [&](size_t x, size_t y) {
    if (margin[x] != margin[y]) return margin[x] > margin[y];
    const Diagonal &dx = diagonals[x], &dy = diagonals[y];
    return std::make_pair(std::min(dx.a, dx.b), std::max(dx.a, dx.b)) <
           std::make_pair(std::min(dy.a, dy.b), std::max(dy.a, dy.b));
  });
  {
    std::vector<Diagonal> sorted;
    for (size_t k : order) sorted.push_back(diagonals[k]);
    diagonals.swap(sorted);
  }
  std::vector<int> parent(pieces.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  auto position_of_edge = [](const std::vector<int>& piece, int from, int to) -> long {
    const size_t n = piece.size();
    for (size_t i = 0; i < n; ++i)
      if (piece[i] == from && piece[(i + 1) % n] == to) return long(i);
    return -1;
  };
  for (const Diagonal& d : diagonals) {
    int p = find(d.fa), q = find(d.fb);
    if (p == q) continue;
    const std::vector<int>& P = pieces[p];
    const std::vector<int>& Q = pieces[q];
    int a = d.a, b = d.b;
    long i = position_of_edge(P, a, b);
    if (i < 0) {
      std::swap(a, b);
      i = position_of_edge(P, a, b);
    }
    long j = position_of_edge(Q, b, a);
    if (i < 0 || j < 0) continue;
    const size_t np = P.size(), nq = Q.size();
    auto at_p = [&](long k) { return pts[P[size_t((k % long(np) + long(np)) % long(np))]]; };
    auto at_q = [&](long k) { return pts[Q[size_t((k % long(nq) + long(nq)) % long(nq))]]; };
    // P = (..., a, b, ...) and Q = (..., b, a, ...), both counter-clockwise.
    if (!not_reflex(at_p(i - 1), pts[a], at_q(j + 2))) continue;
    if (!not_reflex(at_q(j - 1), pts[b], at_p(i + 2))) continue;
    std::vector<int> merged;
    merged.reserve(np + nq - 2);
    for (size_t k = 0; k < np; ++k) merged.push_back(P[(size_t(i) + 1 + k) % np]);  // b ... a
    for (size_t k = 0; k + 2 < nq; ++k) merged.push_back(Q[(size_t(j) + 2 + k) % nq]);
    pieces[p] = std::move(merged);
    pieces[q].clear();
    parent[q] = p;
  }
  std::vector<std::vector<int>> kept;
  for (int k = 0; k < int(pieces.size()); ++k) {
    if (find(k) != k) continue;
    std::vector<int> c = pieces[k];
    std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
    kept.push_back(std::move(c));
  }
  std::sort(kept.begin(), kept.end());
  for (size_t k = 0; k < kept.size(); ++k) {
    std::vector<Vec2> v;
    v.reserve(kept[k].size());
    for (int id : kept[k]) v.push_back(pts[id]);
    ConvexPiece piece;
    piece.vertices = drop_collinear(v);
    piece.box = bounding_box(piece.vertices);
    result.push_back(std::move(piece));
  }
}

}  // namespace

std::vector<ConvexPiece> convex_decomposition(const Shape& shape) {
  std::vector<ConvexPiece> pieces;
  for (const Polygon& poly : shape.polygons) decompose_polygon(poly, pieces);
  return pieces;
}

PreparedShape prepare_shape(Shape shape) {
  PreparedShape out;
  out.pieces = convex_decomposition(shape);
  std::vector<Vec2> outer;
  for (const Polygon& p : shape.polygons) outer.insert(outer.end(), p.outer.begin(), p.outer.end());
  out.box = bounding_box(outer);
  out.wkt = to_wkt(shape);
  out.shape = std::move(shape);
  return out;
}

}  // namespace ebcs
