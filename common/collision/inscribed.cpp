// Inscribed and circumscribed stand-ins for convex pieces with many vertices
// (depth_backends.h). The inscribed piece is a subset of the piece's own vertices, picked
// greedily by area: start from the lowest vertex and the one farthest from it, then keep
// adding the vertex that adds the largest triangle to the hull chosen so far (the one
// farthest beyond its chord). Each split rescans only the arc it cuts, so the cost is
// O(n log k) for a round piece and O(n k) at worst, once per piece.
#include <algorithm>
#include <cmath>
#include <queue>

#include "common/collision/depth_backends.h"

namespace ebcs {
namespace {

inline double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// An arc of the CCW ring from vertex i forward to vertex j (exclusive of both), with the
// vertex farthest beyond the chord i -> j (on its right, the outer side) and twice the
// triangle it would add.
struct Arc {
  size_t i, j, best;
  double gain;
  bool operator<(const Arc& o) const {  // priority_queue: largest gain, then lowest i
    return gain < o.gain || (gain == o.gain && i > o.i);
  }
};

Arc make_arc(const std::vector<Vec2>& v, size_t i, size_t j) {
  const size_t n = v.size();
  Arc a{i, j, i, 0};
  for (size_t m = (i + 1) % n; m != j; m = (m + 1) % n) {
    const double g = cross(v[i], v[m], v[j]);  // > 0: m right of i -> j
    if (g > a.gain) a.gain = g, a.best = m;
  }
  return a;
}

}  // namespace

std::vector<size_t> inscribed_vertex_subset(const std::vector<Vec2>& v, size_t k) {
  const size_t n = v.size();
  std::vector<size_t> all(n);
  for (size_t i = 0; i < n; ++i) all[i] = i;
  if (n <= k || k < 3) return all;
  size_t a = 0;
  for (size_t i = 1; i < n; ++i)
    if (v[i].y < v[a].y || (v[i].y == v[a].y && v[i].x < v[a].x)) a = i;
  size_t b = a;
  double far = -1;
  for (size_t i = 0; i < n; ++i) {
    const double d = std::hypot(v[i].x - v[a].x, v[i].y - v[a].y);
    if (d > far) far = d, b = i;
  }
  if (b == a) return {a};  // all vertices on one point: nothing to inscribe
  std::vector<char> chosen(n, 0);
  chosen[a] = chosen[b] = 1;
  size_t count = 2;
  std::priority_queue<Arc> arcs;
  arcs.push(make_arc(v, a, b));
  arcs.push(make_arc(v, b, a));
  while (count < k && !arcs.empty()) {
    const Arc top = arcs.top();
    if (!(top.gain > 0)) break;  // every remaining vertex lies on the chosen hull's boundary
    arcs.pop();
    chosen[top.best] = 1;
    ++count;
    arcs.push(make_arc(v, top.i, top.best));
    arcs.push(make_arc(v, top.best, top.j));
  }
  std::vector<size_t> out;
  out.reserve(count);
  for (size_t i = 0; i < n; ++i)
    if (chosen[i]) out.push_back(i);
  return out;
}

std::vector<Vec2> circumscribed_polygon(const std::vector<Vec2>& v,
                                        const std::vector<size_t>& subset, double margin) {
  const size_t k = subset.size(), n = v.size();
  if (k < 3 || !(margin > 0)) return {};
  // Edge e runs from subset[e] to subset[e + 1]; the vertices of v beyond its line are exactly
  // those of the arc between them (the line through two vertices of a convex polygon cuts
  // off that arc), so the largest projection over the arc is the piece's support value.
  std::vector<Vec2> normal(k);
  std::vector<double> offset(k);
  for (size_t e = 0; e < k; ++e) {
    const size_t i = subset[e], j = subset[(e + 1) % k];
    const double ex = v[j].x - v[i].x, ey = v[j].y - v[i].y, len = std::hypot(ex, ey);
    if (!(len > 0)) return {};
    const Vec2 u{ey / len, -ex / len};
    double h = u.x * v[i].x + u.y * v[i].y;
    for (size_t m = i;; m = (m + 1) % n) {
      h = std::max(h, u.x * v[m].x + u.y * v[m].y);
      if (m == j) break;
    }
    normal[e] = u;
    offset[e] = h + margin;
  }
  // Corner e: where the lines of edges e - 1 and e meet.
  std::vector<Vec2> out(k);
  for (size_t e = 0; e < k; ++e) {
    const Vec2& u1 = normal[(e + k - 1) % k];
    const Vec2& u2 = normal[e];
    const double c1 = offset[(e + k - 1) % k], c2 = offset[e];
    const double det = u1.x * u2.y - u1.y * u2.x;
    if (!(det > 1e-9)) return {};  // (nearly) parallel neighbours: no trustworthy corner
    out[e] = {(c1 * u2.y - c2 * u1.y) / det, (u1.x * c2 - u2.x * c1) / det};
  }
  // Check, rather than trust, the rounding: the result must be a strictly convex CCW ring
  // with every vertex of v inside each of its edges by at least half the margin.
  for (size_t e = 0; e < k; ++e) {
    const Vec2& p = out[e];
    const Vec2& q = out[(e + 1) % k];
    const Vec2& r = out[(e + 2) % k];
    if (!(cross(p, q, r) > 0)) return {};
    const double len = std::hypot(q.x - p.x, q.y - p.y);
    if (!(len > 0)) return {};
    for (const Vec2& w : v)
      if (!(cross(p, q, w) >= 0.5 * margin * len)) return {};
  }
  return out;
}

}  // namespace ebcs
