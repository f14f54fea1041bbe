#include "common/persistence/filtration.h"

#include "common/persistence/cover_bounds.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ebcs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

void check_alpha_size(const std::vector<uint8_t>& flags, size_t count, const char* what) {
  if (flags.size() != count)
    throw std::invalid_argument(std::string("make_filtration: ") + what + " has " +
                                std::to_string(flags.size()) + " entries for " +
                                std::to_string(count) + " simplices");
}

void check_size(size_t got, size_t count, const char* what) {
  if (got != count)
    throw std::invalid_argument(std::string("make_filtration: ") + what + " has " +
                                std::to_string(got) + " entries for " + std::to_string(count));
}

// ---- Small vector algebra in the lifted space ---------------------------------------------
using Vec3 = std::array<double, 3>;
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// Edge-direction error bound above which a simplex is not refined (b = P(v0)).
constexpr double kMaxDirectionError = 1e-6;

}  // namespace

double ball_aware_simplex_bound(const std::array<double, 3>* lifted, const double* potential,
                                const double* radius, int num_vertices,
                                const std::array<double, 2>& g) {
  if (num_vertices < 1 || num_vertices > 4)
    throw std::invalid_argument("ball_aware_simplex_bound: 1 to 4 vertices");
  int i0 = 0;
  for (int k = 1; k < num_vertices; ++k)
    if (potential[k] < potential[i0]) i0 = k;
  const double p0 = potential[i0];
  const double r0 = radius[i0];
  double second = kInf;
  for (int k = 0; k < num_vertices; ++k)
    if (k != i0) second = std::min(second, potential[k]);
  // No ball, or the opposite face is no higher than v0: nothing to gain.
  if (!(r0 > 0) || !std::isfinite(r0) || !(second > p0)) return p0;
  const Vec3 g3{g[0], g[1], 0.0};
  const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1]);
  if (!(gn > 0) || !std::isfinite(gn)) return p0;

  // m = min_k g3.e_k / |e_k| over the edge vectors e_k = v_k - v0, and a bound `delta` on
  // the error of the computed unit directions: each lifted coordinate (shift included) and
  // each difference is rounded once, at most ~2 eps M per component (M the largest coordinate
  // magnitude), so the direction is off by less than ~4 eps M / |e| plus the normalisation;
  // 8 eps M / |e| + 4 eps bounds it.
  double mag = 0;
  for (int k = 0; k < num_vertices; ++k)
    for (int c = 0; c < 3; ++c) mag = std::max(mag, std::fabs(lifted[k][size_t(c)]));
  double m = kInf, delta = 0;
  for (int k = 0; k < num_vertices; ++k) {
    if (k == i0) continue;
    const Vec3 e = sub(lifted[k], lifted[i0]);
    const double len = norm(e);
    if (!(len > 0) || !std::isfinite(len)) return p0;
    m = std::min(m, dot(g3, e) / len);
    delta = std::max(delta, 8 * kEps * mag / len + 4 * kEps);
  }
  if (!(delta <= kMaxDirectionError)) return p0;
  // The cone of the e_k: every unit u in it is u = sum l_k e_k / |sum l_k e_k|, l_k >= 0, and
  // g3.u = sum l_k (g3.e_k) / |sum l_k e_k| >= m sum l_k |e_k| / |sum l_k e_k| >= m as soon
  // as m >= 0 (triangle inequality). So the minimum over the cone is the minimum over the
  // rays. (v0 is the lowest vertex, so m >= 0 up to rounding: the candidates of a general cone
  // -- -|proj| on a face, -|g3| inside -- are never attained.) A lower bound of m that is not
  // positive gives nothing.
  const double m_low = m - gn * (4 * delta + 1e-13);
  if (!(m_low > 0)) return p0;
  // Then the final product and sum (1e-12 relative) and the rounding of P(v0) itself at
  // coordinates of magnitude M (4 eps |g| M; the clamp below and `second` take the vertex
  // potentials as computed, exactly as kMinVertex does).
  const double lifted_bound =
      p0 + r0 * m_low - 1e-12 * (std::fabs(p0) + r0 * gn) - 4 * kEps * gn * mag;
  const double b = std::min(second, lifted_bound);
  return std::max(p0, b);
}

namespace {

// The walls' flags of one dimension (null: no walls, or none of that dimension), checked
// against the complex's count.
const std::vector<uint8_t>* whole_flags(const WholeInCollision* walls,
                                        std::vector<uint8_t> WholeInCollision::*flags,
                                        size_t count, const char* what) {
  if (!walls || (walls->*flags).empty()) return nullptr;
  if ((walls->*flags).size() != count)
    throw std::invalid_argument(std::string("make_filtration: walls.") + what +
                                " has the wrong size");
  return &(walls->*flags);
}

// Whether each simplex of one dimension is +inf in every direction (FiniteCandidates): in A,
// or certified whole (`whole`, null: none) with every face so; `face_closed` holds the faces'.
// The others go to `open`, ascending. Vertex and face indices are checked.
template <size_t K, size_t F>
void close_dimension(const std::vector<std::array<int32_t, K>>& simplices, int64_t num_vertices,
                     const std::vector<std::array<int32_t, F>>& faces,
                     const std::vector<uint8_t>& face_closed, const std::vector<uint8_t>& in_alpha,
                     const std::vector<uint8_t>* whole, const char* faces_name,
                     std::vector<uint8_t>& closed, std::vector<int32_t>& open) {
  const size_t n = simplices.size();
  const int64_t nf = int64_t(face_closed.size());
  closed.assign(n, 0);
  std::atomic<bool> bad_vertex{false}, bad_face{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t i = r.begin(); i != r.end(); ++i) {
                        bool ok = true;
                        for (size_t k = 0; k < K; ++k)
                          ok = ok && simplices[i][k] >= 0 && simplices[i][k] < num_vertices;
                        bool faces_ok = true;
                        for (size_t k = 0; k < F; ++k)
                          faces_ok = faces_ok && faces[i][k] >= 0 && faces[i][k] < nf;
                        if (!ok) bad_vertex = true;
                        if (!faces_ok) bad_face = true;
                        if (!ok || !faces_ok) continue;
                        bool c = in_alpha[i] != 0;
                        if (!c && whole && (*whole)[i]) {
                          c = true;
                          for (size_t k = 0; k < F; ++k) c = c && face_closed[size_t(faces[i][k])];
                        }
                        closed[i] = c;
                      }
                    });
  if (bad_vertex)
    throw std::invalid_argument("make_filtration: simplex with a vertex index out of range");
  if (bad_face)
    throw std::invalid_argument(std::string("make_filtration: ") + faces_name +
                                " holds an index out of range");
  open.clear();
  for (size_t i = 0; i < n; ++i)
    if (!closed[i]) open.push_back(int32_t(i));
}

// b(sigma) (ball-aware) or the min-vertex value of the simplices `open` of one dimension with K
// vertices (FiniteCandidates), +inf where `whole` (certified walls and pockets, null: none) is
// set; every other simplex is +inf (closed: in A, or whole with its faces).
template <size_t K>
void fill_dimension(const Complex& complex, const std::vector<std::array<int32_t, K>>& simplices,
                    const std::vector<std::array<int8_t, K>>* shifts,
                    const std::vector<int32_t>& open, const std::vector<uint8_t>* whole,
                    const std::vector<double>& potential, const std::vector<double>* radius,
                    const std::array<double, 2>& g, std::vector<double>& value) {
  value.assign(simplices.size(), kInf);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, open.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      std::array<double, 3> lifted[K];
                      double pot[K], rad[K];
                      for (size_t j = r.begin(); j != r.end(); ++j) {
                        const size_t i = size_t(open[j]);
                        if (whole && (*whole)[i]) continue;  // lowered to its faces later
                        for (size_t k = 0; k < K; ++k) pot[k] = potential[size_t(simplices[i][k])];
                        double v = kInf;
                        for (size_t k = 0; k < K; ++k) v = std::min(v, pot[k]);
                        if (radius) {
                          for (size_t k = 0; k < K; ++k) {
                            const int32_t u = simplices[i][k];
                            lifted[k] = shifted_vertex_position(complex, u, (*shifts)[i][k]);
                            rad[k] = (*radius)[size_t(u)];
                          }
                          v = ball_aware_simplex_bound(lifted, pot, rad, int(K), g);
                        }
                        value[i] = v;
                      }
                    });
}

// `offset` such that shifts[k] + offset places vertex k of a simplex (vertices, shifts) in the
// frame of its face (fv, fs): the simplex's shifts are relative to its first vertex, the
// face's to its own, so they differ by one offset, found from the face's vertices. False if
// they do not agree (a vertex twice in one simplex, which a valid complex never has).
template <size_t K, size_t F>
bool shift_offset(const std::array<int32_t, K>& vertices, const std::array<int8_t, K>& shifts,
                  const std::array<int32_t, F>& fv, const std::array<int8_t, F>& fs, int& offset) {
  bool have = false;
  for (size_t j = 0; j < F; ++j) {
    int found = 0, o = 0;
    for (size_t k = 0; k < K; ++k)
      if (vertices[k] == fv[j]) ++found, o = int(fs[j]) - int(shifts[k]);
    if (found != 1) return false;
    if (have && o != offset) return false;
    offset = o, have = true;
  }
  return have;
}

// kCovered, edges: each edge's value raised to covered_edge_bound with its cover balls
// (edge_cover_balls), where that can matter (below its vertices' values, which it is lowered
// to afterwards).
void raise_covered_edges(const Complex& complex, const std::vector<double>& potential,
                         const std::vector<double>& radius, const std::array<double, 2>& g,
                         const std::vector<int32_t>& open,
                         const std::vector<int32_t>& open_triangles, Filtration& f) {
  const double gn = std::hypot(g[0], g[1]);
  // The edges whose bound can matter: below their vertices' values, which they are lowered to
  // afterwards (a fully covered edge, kFullyCovered, can rise above its higher vertex's
  // potential). About one in twenty (obj1 at 200,000 samples: 43,500 of 951,000), so only
  // their triangles are gathered, not every edge's. (The edges not `open` are +inf.)
  std::vector<uint8_t> need(open.size(), 0);
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, open.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k) {
          const size_t e = size_t(open[k]);
          const double value = f.value[1][e];
          if (value == kInf) continue;
          const auto& ev = complex.edges[e];
          need[k] = value < std::min(f.value[0][size_t(ev[0])], f.value[0][size_t(ev[1])]);
        }
      });
  std::vector<int32_t> edges;
  for (size_t k = 0; k < open.size(); ++k)
    if (need[k]) edges.push_back(open[k]);
  std::vector<uint8_t>().swap(need);
  // Their triangles are open too (a closed triangle's edges are closed): only those are read.
  const EdgeTriangles on_edge = edge_triangles(complex, edges, &open_triangles);
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, edges.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k) {
          const size_t e = size_t(edges[k]);
          double& value = f.value[1][e];
          const auto& ev = complex.edges[e];
          const auto& es = complex.edge_shift[e];
          const double pot[2] = {potential[size_t(ev[0])], potential[size_t(ev[1])]};
          const std::array<double, 3> lifted[2] = {shifted_vertex_position(complex, ev[0], es[0]),
                                                   shifted_vertex_position(complex, ev[1], es[1])};
          CoverBalls balls;
          const int64_t first = on_edge.start[k];
          edge_cover_balls(complex, radius, on_edge.triangle.data() + first,
                           size_t(on_edge.start[k + 1] - first), e, balls);
          value = std::max(value, covered_edge_bound(lifted, pot, balls, gn));
        }
      });
}

// kCovered, triangles: each triangle's value raised to covered_triangle_bound with the balls
// of its three vertices and of the tetrahedra's fourth vertices on either side, where that can
// matter (below its edges' values, which it is lowered to afterwards). Edge values must be
// final (lowered).
void raise_covered_triangles(const Complex& complex, const std::vector<double>& potential,
                             const std::vector<double>& radius, const std::array<double, 2>& g,
                             const std::vector<int32_t>& open, Filtration& f) {
  const double gn = std::hypot(g[0], g[1]);
  std::atomic<bool> bad{false};
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, open.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        std::array<double, 3> lifted[3];
        double pot[3];
        for (size_t j = r.begin(); j != r.end(); ++j) {
          const size_t i = size_t(open[j]);  // the others are +inf
          double& value = f.value[2][i];
          if (value == kInf) continue;
          // Above its edges' values the bound is lowered back to them (a fully covered
          // triangle, kFullyCovered, can rise above its highest vertex's potential).
          double stop_at = kInf;
          // Indices checked by finite_candidates.
          for (size_t k = 0; k < 3; ++k)
            stop_at = std::min(stop_at, f.value[1][size_t(complex.triangle_edges[i][k])]);
          // Most triangles stop here: their corners are read only after (they are all over
          // memory).
          if (!(value < stop_at)) continue;
          for (size_t k = 0; k < 3; ++k) {
            const int32_t u = complex.triangles[i][k];
            pot[k] = potential[size_t(u)];
            lifted[k] = shifted_vertex_position(complex, u, complex.triangle_shift[i][k]);
          }
          CoverBalls balls;
          if (!triangle_cover_balls(complex, radius, i, balls)) bad = true;
          value = std::max(value, covered_triangle_bound(lifted, pot, balls, gn, stop_at, {},
                                                         nullptr, nullptr, value));
        }
      });
  if (bad)
    throw std::invalid_argument("make_filtration: triangle_cofaces holds an index out of range");
}

// value[i] = min(value[i], value of its faces) for the simplices `open` (FiniteCandidates),
// faces given by index into face_value (checked by close_dimension). The others are +inf with
// faces that are +inf (in A, a subcomplex, or whole with closed faces): their face values, all
// over memory, are not read.
template <size_t K>
void lower_to_faces(const std::vector<std::array<int32_t, K>>& faces,
                    const std::vector<int32_t>& open, const std::vector<double>& face_value,
                    std::vector<double>& value) {
  tbb::parallel_for(tbb::blocked_range<size_t>(0, open.size(), 4096),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t j = r.begin(); j != r.end(); ++j) {
                        const size_t i = size_t(open[j]);
                        double v = value[i];
                        for (size_t k = 0; k < K; ++k)
                          v = std::min(v, face_value[size_t(faces[i][k])]);
                        value[i] = v;
                      }
                    });
}

// Order-preserving map of a non-NaN double to uint64 (-0 and +0 both map like +0), inverted so
// that larger values come first.
inline uint64_t decreasing_key(double v) {
  if (v == 0) v = 0;  // -0 -> +0: the order compares values, and -0 == +0
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  bits = (bits >> 63) ? ~bits : (bits | (uint64_t(1) << 63));
  return ~bits;
}

struct OrderItem {
  uint64_t key;
  int64_t id;
  bool operator<(const OrderItem& o) const { return key != o.key ? key < o.key : id < o.id; }
};

// All simplices in decreasing value, then lower dim, then lower index. A bucket sort: bucket
// 0 holds +inf, buckets 1..B split [vmin, vmax] by a map that is monotone in the value, so
// equal values share a bucket and buckets come in order; a sequential, stable scatter in
// (dim, index) order fills them, then each bucket is sorted on (key, SimplexId), a strict
// total order. Every step is either sequential or has a unique result: the order does not
// depend on the number of threads.
//
// With `open` (FiniteCandidates' lists, null: every simplex), only the vertices and the
// simplices listed can be finite, the others are +inf: only those are read, and the others'
// ids are written in runs.
std::vector<int64_t> filtration_order(const std::vector<double> (&value)[4],
                                      const std::vector<int32_t> (*open)[4] = nullptr) {
  // Calls fn(i) for each simplex of dimension d that may be finite, ascending.
  auto for_each_open = [&](int d, auto&& fn) {
    if (d == 0 || !open) {
      for (size_t i = 0; i < value[d].size(); ++i) fn(i);
    } else {
      for (const int32_t i : (*open)[d]) fn(size_t(i));
    }
  };
  size_t total = 0, finite = 0, closed = 0;
  double vmin = kInf, vmax = -kInf;
  for (int d = 0; d < 4; ++d) {
    total += value[d].size();
    if (d > 0 && open) closed += value[d].size() - (*open)[d].size();
    for_each_open(d, [&](size_t i) {
      const double v = value[d][i];
      if (v != kInf) vmin = std::min(vmin, v), vmax = std::max(vmax, v), ++finite;
    });
  }
  // A handful of finite values a bucket, so that sorting them is little more than reading
  // them (most simplices are +inf, in bucket 0, which needs no sort).
  size_t num_buckets = std::min<size_t>(size_t(1) << 16, std::max<size_t>(1, finite / 8));
  double scale = 0;
  if (vmax > vmin) {
    scale = double(num_buckets) / (vmax - vmin);
    if (!std::isfinite(scale) || !std::isfinite(vmax - vmin)) scale = 0;
  }
  if (scale == 0) num_buckets = 1;
  const double top = double(num_buckets - 1);
  auto bucket = [&](double v) -> size_t {
    if (v == kInf) return 0;
    return 1 + size_t(std::min(top, (vmax - v) * scale));
  };
  std::vector<size_t> start(num_buckets + 2, 0);
  start[1] = closed;
  for (int d = 0; d < 4; ++d) for_each_open(d, [&](size_t i) { ++start[bucket(value[d][i]) + 1]; });
  for (size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
  // Scatter the ids; the scatter is sequential and stable, so each bucket holds its ids
  // ascending. Then each bucket is sorted on (key, id) in a buffer of its own: the (key, id)
  // pairs of one bucket at a time per thread, not of every simplex at once (16 bytes a simplex
  // beside the order's 8 and the values' 8 was the filtration stage's peak: 0.8 GB at 2,000,000
  // samples).
  std::vector<int64_t> order(total);
  {
    std::vector<size_t> cursor(start.begin(), start.end() - 1);
    for (int d = 0; d < 4; ++d) {
      size_t next = 0;                       // the first simplex of dimension d not yet placed
      auto closed_until = [&](size_t end) {  // +inf, in bucket 0
        int64_t* out = order.data() + cursor[0];
        for (size_t i = next; i < end; ++i) *out++ = SimplexId::make(d, int64_t(i));
        cursor[0] += end - next;
      };
      for_each_open(d, [&](size_t i) {
        closed_until(i);
        order[cursor[bucket(value[d][i])]++] = SimplexId::make(d, int64_t(i));
        next = i + 1;
      });
      closed_until(value[d].size());
    }
  }
  auto value_of = [&](int64_t id) {
    return value[SimplexId::dim(id)][size_t(SimplexId::index(id))];
  };
  tbb::parallel_for(tbb::blocked_range<size_t>(0, num_buckets + 1, 16),
                    [&](const tbb::blocked_range<size_t>& r) {
                      std::vector<OrderItem> items;
                      for (size_t k = r.begin(); k != r.end(); ++k) {
                        // Bucket 0 holds the +inf values: equal keys, ids ascending from the
                        // scatter, so already sorted (and often the largest bucket).
                        if (k == 0) continue;
                        int64_t* lo = order.data() + start[k];
                        int64_t* hi = order.data() + start[k + 1];
                        if (hi - lo < 2) continue;
                        items.resize(size_t(hi - lo));
                        bool sorted = true;  // all-equal keys (ids ascending) need no sort
                        for (int64_t* it = lo; it != hi; ++it) {
                          const size_t j = size_t(it - lo);
                          items[j] = {decreasing_key(value_of(*it)), *it};
                          sorted = sorted && (j == 0 || !(items[j] < items[j - 1]));
                        }
                        if (sorted) continue;
                        if (items.size() > (1 << 16))
                          tbb::parallel_sort(items.begin(), items.end());
                        else
                          std::sort(items.begin(), items.end());
                        for (size_t j = 0; j < items.size(); ++j) lo[j] = items[j].id;
                      }
                      std::vector<OrderItem>().swap(items);
                    });
  return order;
}

}  // namespace

EdgeTriangles edge_triangles(const Complex& complex) {
  std::vector<int32_t> all(complex.num_edges());
  std::iota(all.begin(), all.end(), 0);
  return edge_triangles(complex, all);
}

EdgeTriangles edge_triangles(const Complex& complex, const std::vector<int32_t>& edges,
                             const std::vector<int32_t>* among) {
  const size_t ne = complex.num_edges(), nt = among ? among->size() : complex.num_triangles();
  std::vector<int32_t> slot(ne, -1);
  for (size_t k = 0; k < edges.size(); ++k) {
    if (edges[k] < 0 || size_t(edges[k]) >= ne)
      throw std::invalid_argument("edge_triangles: an edge index out of range");
    slot[size_t(edges[k])] = int32_t(k);
  }
  // One pass over the triangles, in blocks on all threads. Each block lists its (slot,
  // triangle) pairs in triangle order and the blocks are read in order, so every edge's
  // triangles come out ascending whatever the threads.
  constexpr size_t kBlock = size_t(1) << 15;
  const size_t nb = (nt + kBlock - 1) / kBlock;
  std::vector<std::vector<std::pair<int32_t, int32_t>>> found(nb);
  std::atomic<bool> bad{false};
  tbb::parallel_for(size_t(0), nb, [&](size_t b) {
    for (size_t j = b * kBlock; j < std::min(nt, (b + 1) * kBlock); ++j) {
      const int32_t t = among ? (*among)[j] : int32_t(j);
      if (t < 0 || size_t(t) >= complex.num_triangles()) {
        bad = true;
        continue;
      }
      for (const int32_t e : complex.triangle_edges[size_t(t)]) {
        if (e < 0 || size_t(e) >= ne) {
          bad = true;
        } else if (slot[size_t(e)] >= 0) {
          found[b].push_back({slot[size_t(e)], t});
        }
      }
    }
  });
  if (bad)
    throw std::invalid_argument(
        "make_filtration: triangle_edges (or the triangles passed over) holds an index out of "
        "range");
  EdgeTriangles out;
  out.start.assign(edges.size() + 1, 0);
  for (const auto& block : found)
    for (const auto& st : block) ++out.start[size_t(st.first) + 1];
  for (size_t k = 0; k < edges.size(); ++k) out.start[k + 1] += out.start[k];
  out.triangle.resize(static_cast<size_t>(out.start[edges.size()]));
  std::vector<int64_t> cursor(out.start.begin(), out.start.end() - 1);
  for (const auto& block : found)
    for (const auto& st : block) out.triangle[size_t(cursor[size_t(st.first)]++)] = st.second;
  return out;
}

std::vector<int32_t> triangles_around_edge(const Complex& complex, int32_t e, int32_t t0) {
  const size_t nt = complex.num_triangles(), n3 = complex.num_tetrahedra();
  auto on_e = [&](int32_t t) {
    const auto& te = complex.triangle_edges[size_t(t)];
    return te[0] == e || te[1] == e || te[2] == e;
  };
  if (t0 < 0 || size_t(t0) >= nt || !on_e(t0))
    throw std::invalid_argument("triangles_around_edge: the first triangle is not on the edge");
  std::vector<int32_t> out{t0};
  // Each tetrahedron on e holds exactly two triangles on e: from one, the other, and on
  // through that one's other coface. A walk that comes back to t0 went round a cycle.
  bool closed = false;
  for (int side = 0; side < 2 && !closed; ++side) {
    int32_t t = t0, cell = complex.triangle_cofaces[size_t(t0)][size_t(side)];
    while (cell != kOutside) {
      if (cell < 0 || size_t(cell) >= n3)
        throw std::invalid_argument("triangles_around_edge: a coface out of range");
      int32_t next = -1;
      for (const int32_t u : complex.tetrahedron_triangles[size_t(cell)])
        if (u != t && u >= 0 && size_t(u) < nt && on_e(u)) next = u;
      if (next < 0)
        throw std::invalid_argument("triangles_around_edge: a tetrahedron without the edge");
      if (next == t0) {
        closed = true;
        break;
      }
      if (out.size() > nt) throw std::invalid_argument("triangles_around_edge: no end");
      out.push_back(next);
      const auto& cf = complex.triangle_cofaces[size_t(next)];
      cell = cf[0] == cell ? cf[1] : cf[0];
      t = next;
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

void edge_cover_balls(const Complex& complex, const std::vector<double>& radius,
                      const int32_t* triangles, size_t count, size_t e, CoverBalls& balls) {
  const auto& ev = complex.edges[e];
  const auto& es = complex.edge_shift[e];
  balls.add(shifted_vertex_position(complex, ev[0], es[0]), radius[size_t(ev[0])]);
  balls.add(shifted_vertex_position(complex, ev[1], es[1]), radius[size_t(ev[1])]);
  for (size_t j = 0; j < count; ++j) {
    const size_t t = size_t(triangles[j]);
    int offset = 0;
    if (!shift_offset(complex.triangles[t], complex.triangle_shift[t], ev, es, offset)) continue;
    for (size_t k = 0; k < 3; ++k) {
      const int32_t u = complex.triangles[t][k];
      if (u == ev[0] || u == ev[1]) continue;
      balls.add(shifted_vertex_position(complex, u, int(complex.triangle_shift[t][k]) + offset),
                radius[size_t(u)]);
    }
  }
}

bool triangle_cover_balls(const Complex& complex, const std::vector<double>& radius, size_t i,
                          CoverBalls& balls) {
  const size_t nt3 = complex.num_tetrahedra();
  const auto& tri = complex.triangles[i];
  const auto& tsh = complex.triangle_shift[i];
  for (size_t k = 0; k < 3; ++k)
    balls.add(shifted_vertex_position(complex, tri[k], tsh[k]), radius[size_t(tri[k])]);
  bool ok = true;
  for (const int32_t t : complex.triangle_cofaces[i]) {
    if (t == kOutside) continue;
    if (t < 0 || size_t(t) >= nt3) {
      ok = false;
      continue;
    }
    int offset = 0;
    const auto& tv = complex.tetrahedra[size_t(t)];
    const auto& ts = complex.tetrahedron_shift[size_t(t)];
    if (!shift_offset(tv, ts, tri, tsh, offset)) continue;
    for (size_t k = 0; k < 4; ++k) {
      const int32_t u = tv[k];
      if (u == tri[0] || u == tri[1] || u == tri[2]) continue;
      balls.add(shifted_vertex_position(complex, u, int(ts[k]) + offset), radius[size_t(u)]);
    }
  }
  return ok;
}

void sort_filtration(Filtration& f) { f.order = filtration_order(f.value); }

double rounding_tolerance(const Filtration& f) {
  double m = 0;
  for (const double v : f.value[0])
    if (std::isfinite(v)) m = std::max(m, std::fabs(v));
  return 1e-9 * m;
}

void reorder_changed(Filtration& f, std::vector<ChangedValue> changed) {
  const size_t total = f.order.size();
  auto value_of = [&](int64_t id) {
    const int d = SimplexId::dim(id);
    const int64_t i = SimplexId::index(id);
    if (d < 0 || d > 3 || i < 0 || size_t(i) >= f.value[d].size())
      throw std::invalid_argument("reorder_changed: a simplex out of range");
    return f.value[d][size_t(i)];
  };
  auto item = [&](int64_t id) { return OrderItem{decreasing_key(value_of(id)), id}; };
  std::sort(changed.begin(), changed.end(),
            [](const ChangedValue& a, const ChangedValue& b) { return a.id < b.id; });
  changed.erase(std::unique(changed.begin(), changed.end(),
                            [](const ChangedValue& a, const ChangedValue& b) {
                              if (a.id == b.id && decreasing_key(a.was) != decreasing_key(b.was))
                                throw std::invalid_argument(
                                    "reorder_changed: a simplex named with two earlier values");
                              return a.id == b.id;
                            }),
                changed.end());
  if (changed.empty()) return;
  if (changed.size() > total / 64) return sort_filtration(f);  // many: sort them all
  const size_t k = changed.size();
  for (const ChangedValue& c : changed) value_of(c.id);  // checks the range
  auto changed_at = [&](int64_t id) {
    const auto it = std::lower_bound(changed.begin(), changed.end(), id,
                                     [](const ChangedValue& c, int64_t x) { return c.id < x; });
    return it != changed.end() && it->id == id ? &*it : nullptr;
  };
  // The order as it was made: the changed simplices at their earlier values.
  auto made_item = [&](int64_t id) {
    const ChangedValue* c = changed_at(id);
    return c ? OrderItem{decreasing_key(c->was), id} : item(id);
  };
  // Where each changed simplex is: a bisection of the order on its earlier value (a handful of
  // reads each; a pass over the whole order, reading every simplex's flag all over memory,
  // took longer than the rest of the reordering).
  std::vector<size_t> removed(k);
  for (size_t j = 0; j < k; ++j) {
    const OrderItem was{decreasing_key(changed[j].was), changed[j].id};
    size_t lo = 0, hi = total;
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      if (made_item(f.order[mid]) < was)
        lo = mid + 1;
      else
        hi = mid;
    }
    if (lo == total || f.order[lo] != changed[j].id)
      throw std::invalid_argument("reorder_changed: a changed simplex is not in the order");
    removed[j] = lo;
  }
  std::sort(removed.begin(), removed.end());
  // Where each goes: its rank among the others (still sorted), by a bisection of the order
  // that steps over the changed ones (the first unchanged position at or after a probe).
  std::vector<OrderItem> moved;
  moved.reserve(k);
  for (const ChangedValue& c : changed) moved.push_back(item(c.id));
  std::sort(moved.begin(), moved.end());
  auto unchanged_from = [&](size_t q) {
    auto r = std::lower_bound(removed.begin(), removed.end(), q);
    while (r != removed.end() && *r == q) ++q, ++r;
    return q;
  };
  std::vector<size_t> rank(k);
  for (size_t j = 0; j < k; ++j) {
    size_t lo = 0, hi = total;  // the first q whose next unchanged entry comes after moved[j]
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      const size_t u = unchanged_from(mid);
      if (u == total || moved[j] < item(f.order[u]))
        hi = mid;
      else
        lo = mid + 1;
    }
    const size_t u = unchanged_from(lo);
    rank[j] = u - size_t(std::lower_bound(removed.begin(), removed.end(), u) - removed.begin());
  }
  // In place (the order is the largest array of the stage; a copy of it, or two, was the
  // filtration stage's peak), by block moves from the first place that changes: the others
  // move down over the changed ones' places, then up to make room for them from the back.
  int64_t* order = f.order.data();
  size_t write = removed[0];
  for (size_t j = 0; j < k; ++j) {
    const size_t from = removed[j] + 1, to = j + 1 < k ? removed[j + 1] : total;
    std::memmove(order + write, order + from, (to - from) * sizeof(int64_t));
    write += to - from;
  }
  size_t end = total - k;  // the others before `end` are not yet in their final places
  for (size_t j = k; j-- > 0;) {
    std::memmove(order + rank[j] + j + 1, order + rank[j], (end - rank[j]) * sizeof(int64_t));
    order[rank[j] + j] = moved[j].id;
    end = rank[j];
  }
}

std::array<double, 2> potential_gradient(double angle_deg, double force) {
  if (!std::isfinite(angle_deg) || !std::isfinite(force))
    throw std::invalid_argument("potential_gradient: angle and force must be finite");
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0) a += 360.0;
  double c, s;
  if (a == 0) {
    c = 1, s = 0;
  } else if (a == 90) {
    c = 0, s = 1;
  } else if (a == 180) {
    c = -1, s = 0;
  } else if (a == 270) {
    c = 0, s = -1;
  } else {
    const double rad = a * (3.14159265358979323846 / 180.0);
    c = std::cos(rad);
    s = std::sin(rad);
  }
  return {force * c, force * s};
}

std::vector<double> vertex_potentials(const Complex& complex, const std::array<double, 2>& g) {
  std::vector<double> potential(complex.num_vertices());
  tbb::parallel_for(size_t(0), potential.size(), [&](size_t v) {
    potential[v] = g[0] * complex.vertex_position[v][0] + g[1] * complex.vertex_position[v][1];
  });
  return potential;
}

std::vector<double> cover_radii(const Complex& complex) {
  const size_t nv = complex.num_vertices();
  check_size(complex.vertex_radius.size(), nv, "vertex_radius");
  check_size(complex.vertex_sample.size(), nv, "vertex_sample");
  std::vector<double> radius(nv);
  for (size_t v = 0; v < nv; ++v) {
    const double r = complex.vertex_radius[v];
    if (!(r >= 0) || !std::isfinite(r))
      throw std::invalid_argument("make_filtration: bad ball radius at vertex " +
                                  std::to_string(v));
    radius[v] = complex.vertex_sample[v] < 0 ? 0.0 : r;
  }
  return radius;
}

FiniteCandidates finite_candidates(const Complex& complex, const WholeInCollision* walls) {
  const size_t nv = complex.num_vertices(), ne = complex.num_edges(), nt = complex.num_triangles(),
               nk = complex.num_tetrahedra();
  check_alpha_size(complex.vertex_in_alpha, nv, "vertex_in_alpha");
  check_alpha_size(complex.edge_in_alpha, ne, "edge_in_alpha");
  check_alpha_size(complex.triangle_in_alpha, nt, "triangle_in_alpha");
  check_alpha_size(complex.tetrahedron_in_alpha, nk, "tetrahedron_in_alpha");
  check_size(complex.triangle_edges.size(), nt, "triangle_edges");
  check_size(complex.tetrahedron_triangles.size(), nk, "tetrahedron_triangles");
  using Flags = std::vector<uint8_t>;
  const Flags* whole_edge = whole_flags(walls, &WholeInCollision::edge, ne, "edge");
  const Flags* whole_triangle = whole_flags(walls, &WholeInCollision::triangle, nt, "triangle");
  const Flags* whole_tetrahedron =
      whole_flags(walls, &WholeInCollision::tetrahedron, nk, "tetrahedron");
  FiniteCandidates out;
  out.walls = walls;
  out.counts = {nv, ne, nt, nk};
  const int64_t n = int64_t(nv);
  Flags closed_edge, closed_triangle, closed_tetrahedron;
  close_dimension(complex.edges, n, complex.edges, complex.vertex_in_alpha, complex.edge_in_alpha,
                  whole_edge, "edges", closed_edge, out.open[1]);
  close_dimension(complex.triangles, n, complex.triangle_edges, closed_edge,
                  complex.triangle_in_alpha, whole_triangle, "triangle_edges", closed_triangle,
                  out.open[2]);
  close_dimension(complex.tetrahedra, n, complex.tetrahedron_triangles, closed_triangle,
                  complex.tetrahedron_in_alpha, whole_tetrahedron, "tetrahedron_triangles",
                  closed_tetrahedron, out.open[3]);
  return out;
}

Filtration make_filtration(const Complex& complex, double angle_deg, double force,
                           FiltrationValues values, const WholeInCollision* walls,
                           const FiniteCandidates* candidates) {
  const std::array<double, 2> g = potential_gradient(angle_deg, force);
  const size_t nv = complex.num_vertices();
  if (nv >= size_t(std::numeric_limits<int32_t>::max()))
    throw std::invalid_argument("make_filtration: too many vertices");
  const bool covered = values == FiltrationValues::kCovered;
  const bool ball_aware = values == FiltrationValues::kBallAware || covered;
  if (!ball_aware && values != FiltrationValues::kMinVertex)
    throw std::invalid_argument("make_filtration: unknown value rule");
  // Only kCovered takes the walls.
  if (!covered) walls = nullptr;
  FiniteCandidates own;
  if (!candidates) {
    own = finite_candidates(complex, walls);  // checks the flags and every index
    candidates = &own;
  } else if (candidates->walls != walls ||
             candidates->counts != std::array<size_t, 4>{nv, complex.num_edges(),
                                                         complex.num_triangles(),
                                                         complex.num_tetrahedra()}) {
    throw std::invalid_argument(
        "make_filtration: the finite candidates were made for other walls or another complex");
  }
  const std::vector<int32_t>(&open)[4] = candidates->open;

  Filtration f;
  f.angle_deg = angle_deg;
  f.force = force;

  const std::vector<double> potential = vertex_potentials(complex, g);
  for (size_t v = 0; v < nv; ++v)
    if (!std::isfinite(potential[v]))
      throw std::invalid_argument("make_filtration: non-finite potential at vertex " +
                                  std::to_string(v));

  // Effective radii (frame vertices are free: radius 0 whatever is stored).
  std::vector<double> radius;
  if (ball_aware) {
    check_size(complex.vertex_radius.size(), nv, "vertex_radius");
    check_size(complex.vertex_sample.size(), nv, "vertex_sample");
    check_size(complex.edge_shift.size(), complex.num_edges(), "edge_shift");
    check_size(complex.triangle_shift.size(), complex.num_triangles(), "triangle_shift");
    check_size(complex.tetrahedron_shift.size(), complex.num_tetrahedra(), "tetrahedron_shift");
    if (covered)
      check_size(complex.triangle_cofaces.size(), complex.num_triangles(), "triangle_cofaces");
    if (!std::isfinite(complex.period))
      throw std::invalid_argument("make_filtration: non-finite period");
    radius = cover_radii(complex);
  }
  const std::vector<double>* rad = ball_aware ? &radius : nullptr;

  f.value[0].resize(nv);
  tbb::parallel_for(size_t(0), nv, [&](size_t v) {
    f.value[0][v] = complex.vertex_in_alpha[v] ? kInf : potential[v];
  });
  // Wholly in the collision space (kCovered's walls): no free pose, so +inf (then lowered to
  // the faces), set as the values are filled.
  fill_dimension(complex, complex.edges, &complex.edge_shift, open[1],
                 whole_flags(walls, &WholeInCollision::edge, complex.num_edges(), "edge"),
                 potential, rad, g, f.value[1]);
  fill_dimension(
      complex, complex.triangles, &complex.triangle_shift, open[2],
      whole_flags(walls, &WholeInCollision::triangle, complex.num_triangles(), "triangle"),
      potential, rad, g, f.value[2]);
  fill_dimension(complex, complex.tetrahedra, &complex.tetrahedron_shift, open[3],
                 whole_flags(walls, &WholeInCollision::tetrahedron, complex.num_tetrahedra(),
                             "tetrahedron"),
                 potential, rad, g, f.value[3]);
  if (ball_aware) {
    // Monotone by lowering, bottom-up (with min-vertex values this is the identity).
    if (covered) raise_covered_edges(complex, potential, radius, g, open[1], open[2], f);
    lower_to_faces(complex.edges, open[1], f.value[0], f.value[1]);
    if (covered) raise_covered_triangles(complex, potential, radius, g, open[2], f);
    lower_to_faces(complex.triangle_edges, open[2], f.value[1], f.value[2]);
    lower_to_faces(complex.tetrahedron_triangles, open[3], f.value[2], f.value[3]);
  }

  f.order = filtration_order(f.value, &open);
  return f;
}

FiltrationPositions filtration_positions(const Filtration& filtration) {
  FiltrationPositions pos;
  size_t total = 0;
  for (int d = 0; d < 4; ++d) {
    pos[d].assign(filtration.value[d].size(), -1);
    total += pos[d].size();
  }
  const std::vector<int64_t>& order = filtration.order;
  if (order.size() != total)
    throw std::invalid_argument("filtration_positions: order has " + std::to_string(order.size()) +
                                " entries for " + std::to_string(total) + " simplices");
  std::atomic<bool> bad{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, order.size(), 1 << 14),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t p = r.begin(); p != r.end(); ++p) {
                        const int d = SimplexId::dim(order[p]);
                        const int64_t i = SimplexId::index(order[p]);
                        if (d < 0 || d > 3 || i >= int64_t(pos[d].size())) {
                          bad = true;
                          continue;
                        }
                        pos[d][size_t(i)] = int64_t(p);
                      }
                    });
  if (bad) throw std::invalid_argument("filtration_positions: order holds a simplex out of range");
  for (int d = 0; d < 4; ++d)
    for (const int64_t p : pos[d])
      if (p < 0) throw std::invalid_argument("filtration_positions: order misses a simplex");
  return pos;
}

}  // namespace ebcs
