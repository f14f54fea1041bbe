#include "common/complex/padded_triangulation.h"

#include "common/geometry/cgal_kernel.h"
#include <CGAL/Fixed_alpha_shape_3.h>
#include <CGAL/Fixed_alpha_shape_cell_base_3.h>
#include <CGAL/Fixed_alpha_shape_vertex_base_3.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include "common/complex/omitted_copies.h"
#include "common/util/run_observer.h"
#include "common/util/timer.h"

namespace ebcs {
namespace {

using K = ebcs::cgal::Epick;
using Wp = K::Weighted_point_3;
using P3 = K::Point_3;

// Vertex info: which base point, shifted by how many periods.
struct Copy {
  int32_t base = 0;
  int8_t shift = 0;
};

// Cell info of the direct classification: cached in-A flags (see DirectClassifier). The
// extraction runs on several threads, and a flag may be cached into a neighbouring cell that
// another thread is working on: flags are only ever ORed in, atomically, together with their
// "done" bit, and every thread computes the same value for the same simplex, so the races
// are benign (at worst a simplex is classified twice).
struct CellFlags {
  uint32_t bits = 0;
};
inline uint32_t load_bits(const CellFlags& f) { return __atomic_load_n(&f.bits, __ATOMIC_RELAXED); }
inline void or_bits(CellFlags& f, uint32_t b) { __atomic_fetch_or(&f.bits, b, __ATOMIC_RELAXED); }

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vbi = CGAL::Triangulation_vertex_base_with_info_3<Copy, K, Vb0>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                    CGAL::Discard_hidden_points>;

// The reference: CGAL's Fixed_alpha_shape_3 over the whole padded triangulation.
using VbRef = CGAL::Fixed_alpha_shape_vertex_base_3<K, Vbi>;
using CbRef = CGAL::Fixed_alpha_shape_cell_base_3<K, Cb0>;
using RtRef = CGAL::Regular_triangulation_3<K, CGAL::Triangulation_data_structure_3<VbRef, CbRef>>;
using Alpha = CGAL::Fixed_alpha_shape_3<RtRef>;

// The direct classification. (CGAL's Parallel_tag insertion was tried: on 2 shared cores it
// was 1.5-4x slower than sequential insertion for 286k points, and its Concurrent_compact_container
// needs TBB's scalable allocator, libtbbmalloc, which is not linked.)
using CbDirect = CGAL::Triangulation_cell_base_with_info_3<CellFlags, K, Cb0>;
using RtSeq = CGAL::Regular_triangulation_3<
    K, CGAL::Triangulation_data_structure_3<Vbi, CbDirect, CGAL::Sequential_tag>>;

// Index of the edge (i, j) of a cell, i != j, in the order 01, 02, 03, 12, 13, 23.
constexpr int kEdgeIndex[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};
// The two other indices of edge e.
constexpr int kOther[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};

// Fixed_alpha_shape_3's classification at alpha = 0 (CGAL/Fixed_alpha_shape_3.h), reproduced
// exactly with the same kernel predicates, but evaluated lazily: only for the simplices asked
// for (the owned ones) and what their classification depends on, each once, cached in the
// cells' flags. A simplex is "in A" when Fixed_alpha_shape_3 does not classify it EXTERIOR:
//  - cell: finite and the squared radius of its orthogonal sphere is <= 0 (INTERIOR);
//  - finite facet: a coface cell is in A, or (its smallest orthogonal sphere's squared radius
//    is <= 0 and it is Gabriel: no finite opposite vertex of a coface is on the bounded side
//    of that sphere);
//  - finite edge: an incident finite facet is in A, or (squared radius of the smallest
//    orthogonal sphere <= 0 and no finite vertex of its link is on the bounded side of it);
//  - finite vertex: an incident finite edge is in A, or (weight >= 0 and Gabriel: its nearest
//    power vertex is not on the bounded side of its own sphere).
// Infinite simplices are EXTERIOR. Cell flag bits: 0 cell done, 1 cell in A; 2 + 2i facet i
// done, 3 + 2i facet i in A; 10 + 2e edge e done, 11 + 2e edge e in A (e = kEdgeIndex).
template <class Tr>
class DirectClassifier {
 public:
  using Cell_handle = typename Tr::Cell_handle;
  using Vertex_handle = typename Tr::Vertex_handle;

  // vertex_mark: per base point, set to 1 when an edge in A with that unshifted point as an
  // endpoint is found (so such vertices need no further test).
  DirectClassifier(const Tr& tr, std::vector<uint8_t>* vertex_mark)
      : tr_(tr),
        radius_(tr.geom_traits().compare_weighted_squared_radius_3_object()),
        side_(tr.geom_traits().power_side_of_bounded_power_sphere_3_object()),
        vertex_mark_(vertex_mark) {
    ring_.reserve(32);
    star_.reserve(64);
  }

  bool cell(Cell_handle c) {
    const uint32_t b = load_bits(c->info());
    if (b & 1u) return (b & 2u) != 0;
    const bool in = !tr_.is_infinite(c) && !any_apart(c, -1) &&
                    radius_(c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
                            c->vertex(3)->point(), 0) != CGAL::POSITIVE;
    or_bits(c->info(), 1u | (in ? 2u : 0u));
    return in;
  }

  // (c, i) must be a finite facet.
  bool facet(Cell_handle c, int i) {
    const uint32_t done = 4u << (2 * i);
    const uint32_t b = load_bits(c->info());
    if (b & done) return (b & (done << 1)) != 0;
    if (any_apart(c, i)) {  // nor can its cofaces be in A
      or_bits(c->info(), done);
      return false;
    }
    if (cell(c)) {
      or_bits(c->info(), done | (done << 1));
      return true;
    }
    const Cell_handle n = c->neighbor(i);
    const int ni = n->index(c);
    bool in = cell(n);
    if (!in) {
      const Wp& a = c->vertex((i + 1) & 3)->point();
      const Wp& b = c->vertex((i + 2) & 3)->point();
      const Wp& d = c->vertex((i + 3) & 3)->point();
      in = radius_(a, b, d, 0) != CGAL::POSITIVE &&
           (tr_.is_infinite(c->vertex(i)) ||
            side_(a, b, d, c->vertex(i)->point()) != CGAL::ON_BOUNDED_SIDE) &&
           (tr_.is_infinite(n->vertex(ni)) ||
            side_(a, b, d, n->vertex(ni)->point()) != CGAL::ON_BOUNDED_SIDE);
    }
    or_bits(c->info(), done | (in ? done << 1 : 0u));
    const uint32_t ndone = 4u << (2 * ni);
    or_bits(n->info(), ndone | (in ? ndone << 1 : 0u));
    return in;
  }

  // (c, i, j) must be a finite edge.
  bool edge(Cell_handle c, int i, int j) {
    const uint32_t done = 1u << (10 + 2 * kEdgeIndex[i][j]);
    const uint32_t bits = load_bits(c->info());
    if (bits & done) return (bits & (done << 1)) != 0;
    const Vertex_handle v1 = c->vertex(i), v2 = c->vertex(j);
    if (apart(v1->point(), v2->point())) {  // nor can any coface be in A
      or_bits(c->info(), done);
      return false;
    }
    // Shortcuts without going round the edge: c or one of its two facets through the edge
    // is in A.
    const int k = other(i, j, 0), l = other(i, j, 1);
    if (cell(c) || (!tr_.is_infinite(c->vertex(l)) && facet(c, k)) ||
        (!tr_.is_infinite(c->vertex(k)) && facet(c, l))) {
      or_bits(c->info(), done | (done << 1));
      mark(v1, v2);
      return true;
    }
    ring_.clear();
    auto circ = tr_.incident_cells(c, i, j), end = circ;
    do {
      const Cell_handle r = circ;
      ring_.push_back({r, r->index(v1), r->index(v2)});
    } while (++circ != end);
    bool in = false;
    for (const RingCell& r : ring_)
      if (cell(r.c)) {  // its two facets through the edge are in A
        in = true;
        break;
      }
    for (size_t m = 0; m < ring_.size() && !in; ++m) {
      const RingCell& r = ring_[m];
      const int o1 = other(r.a, r.b, 0), o2 = other(r.a, r.b, 1);
      // The facet opposite o1 contains the edge and o2 (finite iff o2 is).
      in = (!tr_.is_infinite(r.c->vertex(o2)) && facet(r.c, o1)) ||
           (!tr_.is_infinite(r.c->vertex(o1)) && facet(r.c, o2));
    }
    if (!in) {
      const Wp& p = v1->point();
      const Wp& q = v2->point();
      in = radius_(p, q, 0) != CGAL::POSITIVE;
      for (size_t m = 0; m < ring_.size() && in; ++m) {
        const RingCell& r = ring_[m];
        for (int o = 0; o < 2 && in; ++o) {
          const Vertex_handle w = r.c->vertex(other(r.a, r.b, o));
          if (!tr_.is_infinite(w) && side_(p, q, w->point()) == CGAL::ON_BOUNDED_SIDE) in = false;
        }
      }
    }
    // Cache the result in every cell round the edge.
    for (const RingCell& r : ring_) {
      const uint32_t d = 1u << (10 + 2 * kEdgeIndex[r.a][r.b]);
      or_bits(r.c->info(), d | (in ? d << 1 : 0u));
    }
    if (in) mark(v1, v2);
    return in;
  }

  // v finite.
  bool vertex(Vertex_handle v) {
    star_.clear();
    tr_.incident_cells(v, std::back_inserter(star_));
    // An incident edge already classified in A.
    for (const Cell_handle& r : star_) {
      const int iv = r->index(v);
      for (int k = 0; k < 4; ++k) {
        if (k == iv) continue;
        const uint32_t d = 1u << (10 + 2 * kEdgeIndex[iv][k]);
        if ((load_bits(r->info()) & (d << 1)) && !tr_.is_infinite(r->vertex(k))) return true;
      }
    }
    if (radius_(v->point(), 0) != CGAL::POSITIVE) {
      const Vertex_handle nearest = tr_.nearest_power_vertex(
          tr_.geom_traits().construct_point_3_object()(v->point()), v->cell());
      if (side_(v->point(), nearest->point()) != CGAL::ON_BOUNDED_SIDE) return true;
    }
    for (const Cell_handle& r : star_) {
      const int iv = r->index(v);
      for (int k = 0; k < 4; ++k)
        if (k != iv && !tr_.is_infinite(r->vertex(k)) && edge(r, iv, k)) return true;
    }
    return false;
  }

 private:
  // Disjoint balls (with a relative margin far above rounding): a simplex of A has balls with
  // a common point (a cell or facet of A contains its orthocentre in every ball, an edge of
  // A its radical centre, and faces of A inherit it from their cofaces), so a simplex with
  // two disjoint balls, and every coface of it, is not in A. This only saves predicates:
  // the classification is unchanged.
  static bool apart(const Wp& a, const Wp& b) {
    const double dx = a.x() - b.x(), dy = a.y() - b.y(), dz = a.z() - b.z();
    const double reach =
        std::sqrt(std::max(a.weight(), 0.0)) + std::sqrt(std::max(b.weight(), 0.0));
    return dx * dx + dy * dy + dz * dz > reach * reach * (1 + 1e-9) + 1e-300;
  }
  // Whether two of the finite vertices of c other than `skip` have disjoint balls.
  bool any_apart(Cell_handle c, int skip) const {
    for (int a = 0; a < 4; ++a) {
      if (a == skip || tr_.is_infinite(c->vertex(a))) continue;
      for (int b = a + 1; b < 4; ++b)
        if (b != skip && !tr_.is_infinite(c->vertex(b)) &&
            apart(c->vertex(a)->point(), c->vertex(b)->point()))
          return true;
    }
    return false;
  }
  struct RingCell {
    Cell_handle c;
    int a, b;  // the edge's vertices in c
  };
  void mark(Vertex_handle v1, Vertex_handle v2) {
    if (!vertex_mark_) return;
    for (Vertex_handle v : {v1, v2})
      if (v->info().shift == 0)
        __atomic_store_n(&(*vertex_mark_)[v->info().base], uint8_t(1), __ATOMIC_RELAXED);
  }
  // The m-th (0 or 1) index of {0, 1, 2, 3} other than a and b.
  static int other(int a, int b, int m) { return kOther[kEdgeIndex[a][b]][m]; }

  const Tr& tr_;
  K::Compare_weighted_squared_radius_3 radius_;
  K::Power_side_of_bounded_power_sphere_3 side_;
  std::vector<uint8_t>* vertex_mark_;
  std::vector<RingCell> ring_;
  std::vector<Cell_handle> star_;
};

class ReferenceClassifier {
 public:
  using Cell_handle = Alpha::Cell_handle;
  using Vertex_handle = Alpha::Vertex_handle;
  explicit ReferenceClassifier(const Alpha& alpha) : a_(alpha) {}
  bool cell(Cell_handle c) { return a_.classify(c) != Alpha::EXTERIOR; }
  bool facet(Cell_handle c, int i) { return a_.classify(Alpha::Facet(c, i)) != Alpha::EXTERIOR; }
  bool edge(Cell_handle c, int i, int j) {
    return a_.classify(Alpha::Edge(c, i, j)) != Alpha::EXTERIOR;
  }
  bool vertex(Vertex_handle v) { return a_.classify(v) != Alpha::EXTERIOR; }

 private:
  const Alpha& a_;
};

// Power centre and radius^2 of four weighted points, relative to the first (in doubles; the
// caller adds a safety margin).
bool orthosphere(const std::array<std::array<double, 3>, 4>& p, const std::array<double, 4>& w,
                 std::array<double, 3>& centre, double& radius2) {
  double a[3][3], b[3];
  for (int i = 0; i < 3; ++i) {
    double n2 = 0;
    for (int k = 0; k < 3; ++k) {
      a[i][k] = 2 * (p[i + 1][k] - p[0][k]);
      n2 += (p[i + 1][k] - p[0][k]) * (p[i + 1][k] - p[0][k]);
    }
    b[i] = n2 - w[i + 1] + w[0];
  }
  double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1]) -
               a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0]) +
               a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
  if (!(std::abs(det) > 0)) return false;
  double u[3];
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) m[i][k] = k == c ? b[i] : a[i][k];
    u[c] = (m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
            m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
            m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])) /
           det;
  }
  radius2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2] - w[0];
  for (int k = 0; k < 3; ++k) centre[k] = p[0][k] + u[k];
  return std::isfinite(radius2);
}

// What one chunk of cells contributes to the extraction, beside its cells.
struct ChunkResult {
  int64_t finite = 0, failing = 0;
  double padding_needed = 0;
  bool degenerate = false;
};

// The part of the base period a triangulation owns, [a, b), and its padding: it holds the
// copies with z in [a - pad, b + pad).
struct Window {
  double a = 0, b = 0, pad = 0;
  bool owns(double z) const { return z >= a && z < b; }
};

// Cells are processed in fixed chunks of CGAL's cell order: chunk k is the kChunk cells from
// its first one on.
constexpr size_t kChunk = 8192;

template <class Tr>
std::vector<typename Tr::All_cells_iterator> chunk_starts(const Tr& tr) {
  std::vector<typename Tr::All_cells_iterator> starts;
  size_t n = 0;
  for (auto it = tr.all_cells_begin(); it != tr.all_cells_end(); ++it, ++n)
    if (n % kChunk == 0) starts.push_back(it);
  return starts;
}

// Cell c's vertices in rank order (by (rank, shift); the infinite vertex last) into rc.rank,
// rc.shift and local (position in rank order -> CGAL index); false if the cell is not owned
// by the window (its lowest-rank vertex unshifted and in the window's part of the period).
// `degenerate`: two vertices are copies of one point.
template <class Tr>
bool owned_cell(const Tr& tr, typename Tr::Cell_handle c, const PaddedTriangulationInput& in,
                const Window& win, RawCell& rc, std::array<int, 4>& local, bool& degenerate) {
  const auto vkey = [&](typename Tr::Vertex_handle v) {
    return tr.is_infinite(v) ? (int64_t(kInfiniteRank) << 8)
                             : (int64_t(v->info().base) << 8) + (v->info().shift + 128);
  };
  std::array<std::pair<int64_t, int>, 4> order;
  for (int j = 0; j < 4; ++j) order[j] = {vkey(c->vertex(j)), j};
  const auto lowest = *std::min_element(order.begin(), order.end());
  const auto low = c->vertex(lowest.second);
  if (tr.is_infinite(low) || low->info().shift != 0 ||
      !win.owns(in.position[low->info().base][2]))
    return false;
  std::sort(order.begin(), order.end());
  degenerate = false;
  for (int j = 0; j < 4; ++j) {
    local[j] = order[j].second;
    auto v = c->vertex(local[j]);
    if (tr.is_infinite(v)) {
      rc.rank[j] = kInfiniteRank;
      rc.shift[j] = 0;
    } else {
      rc.rank[j] = v->info().base;
      rc.shift[j] = v->info().shift;
    }
    if (j > 0 && rc.rank[j] == rc.rank[j - 1]) degenerate = true;
  }
  return true;
}

// The cells each chunk of the window extracts (owned, and not degenerate): the first pass,
// so that every slab's cells can be written straight into one array.
template <class Tr>
std::vector<int64_t> owned_per_chunk(const Tr& tr, const PaddedTriangulationInput& in,
                                     const Window& win) {
  const auto starts = chunk_starts(tr);
  std::vector<int64_t> count(starts.size(), 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, starts.size(), 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      for (size_t k = r.begin(); k != r.end(); ++k) {
                        auto it = starts[k];
                        RawCell rc;
                        std::array<int, 4> local;
                        bool degenerate = false;
                        for (size_t i = 0; i < kChunk && it != tr.all_cells_end(); ++i, ++it)
                          if (owned_cell(tr, it, in, win, rc, local, degenerate) && !degenerate)
                            ++count[k];
                      }
                    });
  return count;
}

// Owned cells of the window (with their in-A flags from the classifier), the padding check,
// and the window's base vertices. The chunks run on all threads, each with its own
// classifier; chunk k writes its cells at cells[offset[k]...] (offset from owned_per_chunk's
// counts), so the result does not depend on the thread count. make_classifier() gives a
// classifier; vertices are classified on one thread (CGAL's incident_cells marks cells as it
// visits them).
template <class Tr, class MakeClassifier>
void extract(const Tr& tr, const PaddedTriangulationInput& in, const Window& win,
             const OmittedCopies& omitted, MakeClassifier make_classifier,
             PaddedTriangulation& out, RawCell* cells, const std::vector<int64_t>& offset) {
  using Cell_handle = typename Tr::Cell_handle;
  const double L = in.period, wmax = omitted.max_weight();
  static const int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

  const auto starts = chunk_starts(tr);
  if (offset.size() != starts.size() + 1)
    throw std::logic_error("extract: the chunks changed between the passes");
  std::vector<ChunkResult> chunks(starts.size());

  // Writes the cell at `at` if it is owned and not degenerate; returns whether it did.
  const auto process = [&](Cell_handle c, auto& cl, ChunkResult& o, RawCell* at) {
    const bool infinite = tr.is_infinite(c);
    if (!infinite) ++o.finite;
    RawCell rc;
    std::array<int, 4> local;
    bool degenerate = false;
    if (!owned_cell(tr, c, in, win, rc, local, degenerate)) return false;
    if (!infinite) {
      const bool frame_only = rc.rank[0] >= in.num_samples;
      rc.cell_in_alpha = cl.cell(c);
      std::array<std::array<double, 3>, 4> p;
      std::array<double, 4> w;
      for (int j = 0; j < 4; ++j) {
        const Wp& q = c->vertex(local[j])->point();
        p[j] = {q.x(), q.y(), q.z()};
        w[j] = q.weight();
      }
      std::array<double, 3> centre;
      double r2 = 0;
      bool ok = frame_only || orthosphere(p, w, centre, r2);
      if (ok && !frame_only) {
        // Any copy beyond the padding has weight <= wmax, so it is outside the orthosphere
        // (power > 0) once its z-distance to the centre exceeds sqrt(r2 + wmax): then the cell
        // is certainly fine. A 1e-6 relative margin covers the rounding of the centre.
        // Otherwise the left-out copies near the sphere decide (omitted_copies.h).
        const double reach = std::sqrt(std::max(r2 + wmax, 0.0)) * (1 + 1e-6) + 1e-9 * L;
        if (centre[2] - reach < win.a - win.pad || centre[2] + reach > win.b + win.pad) {
          const double depth = omitted.conflict_depth(centre, r2, win.a, win.b, win.pad);
          o.padding_needed = std::max(o.padding_needed, depth);
          ok = depth == 0;
        }
      }
      if (!ok) {
        ++o.failing;
      } else if (degenerate && frame_only) {
        // Frame-only cells are not padding-checked (the frame's hull layer makes slivers with
        // huge orthospheres); one that joins a point to its own copy is an artefact of too
        // little padding.
        ++o.failing;
      } else if (degenerate) {
        // A true periodic cell with two copies of one point: the period is too short for
        // the samples to form a simplicial complex of the torus.
        o.degenerate = true;
      }
    }
    if (degenerate) return false;
    for (int j = 0; j < 4; ++j) {
      // Facets with the infinite vertex (rank order: it is last) are EXTERIOR.
      if (j != 3 && rc.rank[3] == kInfiniteRank) continue;
      if (cl.facet(c, local[j])) rc.facet_in_alpha |= 1 << j;
    }
    for (int e = 0; e < 6; ++e) {
      if (rc.rank[kEdge[e][1]] == kInfiniteRank) continue;
      if (cl.edge(c, local[kEdge[e][0]], local[kEdge[e][1]])) rc.edge_in_alpha |= 1 << e;
    }
    *at = rc;
    return true;
  };

  std::atomic<bool> miscounted{false};
  tbb::parallel_for(tbb::blocked_range<size_t>(0, chunks.size(), 1),
                    [&](const tbb::blocked_range<size_t>& r) {
                      auto cl = make_classifier();
                      for (size_t k = r.begin(); k != r.end(); ++k) {
                        ChunkResult& o = chunks[k];
                        RawCell* at = cells + offset[k];
                        RawCell* const stop = cells + offset[k + 1];
                        auto it = starts[k];
                        for (size_t i = 0; i < kChunk && it != tr.all_cells_end(); ++i, ++it) {
                          RawCell scratch;
                          if (process(it, cl, o, at < stop ? at : &scratch)) ++at;
                        }
                        if (at != stop) miscounted = true;
                      }
                    });
  if (miscounted) throw std::logic_error("extract: a chunk's cells differ from its count");
  for (const ChunkResult& o : chunks) {
    out.finite_cells_total += o.finite;
    out.cells_failing_padding += o.failing;
    out.padding_needed = std::max(out.padding_needed, o.padding_needed);
    out.degenerate = out.degenerate || o.degenerate;
  }
  out.padding_sufficient = out.cells_failing_padding == 0;

  Timer t_vertices;
  auto cl = make_classifier();
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    const Copy& c = v->info();
    if (c.shift != 0 || !win.owns(in.position[c.base][2])) continue;
    out.base_vertex_present[c.base] = 1;
    // A frame point is a free pose, never in A (padded_triangulation.h): not classified. Its
    // zero weight makes the test its costliest (a nearest power vertex search each).
    if (c.base >= in.num_samples) continue;
    if (!out.base_vertex_in_alpha[c.base]) out.base_vertex_in_alpha[c.base] = cl.vertex(v);
  }
  out.vertex_seconds = t_vertices.seconds();
}

std::atomic<bool> g_reference_alpha_shape{false};

using CopyPoint = std::pair<Wp, Copy>;

// The copies (any shift, 0 included) with z in the window [lo1, hi1) but not in [lo0, hi0)
// (empty when lo0 == hi0), leaving out the base points marked in `skip` (if given).
std::vector<CopyPoint> band(const PaddedTriangulationInput& in, double lo0, double hi0, double lo1,
                            double hi1, const std::vector<uint8_t>* skip = nullptr) {
  const double L = in.period;
  std::vector<CopyPoint> points;
  if (lo0 == hi0) points.reserve(size_t(double(in.position.size()) * (hi1 - lo1) / L * 1.05));
  for (int32_t i = 0; i < int32_t(in.position.size()); ++i) {
    if (skip && (*skip)[i]) continue;
    const auto& p = in.position[i];
    for (int k = int(std::floor((lo1 - p[2]) / L)); k <= int(std::ceil((hi1 - p[2]) / L)); ++k) {
      const double z = k == 0 ? p[2] : p[2] + k * L;
      if (z >= lo1 && z < hi1 && !(z >= lo0 && z < hi0))
        points.emplace_back(Wp(P3(p[0], p[1], z), in.weight[i]), Copy{i, int8_t(k)});
    }
  }
  return points;
}

// CGAL's insert(first, last) of points with info (Regular_triangulation_3::insert_with_info,
// sequential), written out so that a stop request (common/util/run_observer.h) is seen between
// insertions: the same spatial sort of the same points through the same traits, then the same
// located insertions with the same hints, so the very same triangulation.
template <class Rt>
void insert_with_checkpoints(Rt& rt, const std::vector<CopyPoint>& copies) {
  using Gt = typename Rt::Geom_traits;
  using Construct = typename Gt::Construct_point_3;
  using Ret = typename boost::result_of<const Construct(const Wp&)>::type;
  std::vector<Wp> points;
  std::vector<Copy> infos;
  std::vector<std::size_t> indices;
  points.reserve(copies.size());
  infos.reserve(copies.size());
  indices.reserve(copies.size());
  for (const CopyPoint& c : copies) {
    indices.push_back(points.size());
    points.push_back(c.first);
    infos.push_back(c.second);
  }
  struct Bare {
    Ret operator()(const std::size_t& i) const { return cp(pts[i]); }
    const std::vector<Wp>& pts;
    const Construct cp;
  };
  using Map = boost::function_property_map<Bare, std::size_t, Ret>;
  const Bare bare{points, rt.geom_traits().construct_point_3_object()};
  CGAL::spatial_sort(indices.begin(), indices.end(),
                     CGAL::Spatial_sort_traits_adapter_3<Gt, Map>(
                         boost::make_function_property_map<std::size_t, Ret, Bare>(bare),
                         rt.geom_traits()));
  typename Rt::Cell_handle hint;
  constexpr std::size_t kCheckEvery = 4096;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (k % kCheckEvery == 0) checkpoint();
    const std::size_t i = indices[k];
    typename Rt::Locate_type lt;
    int li, lj;
    const typename Rt::Cell_handle c = rt.locate(points[i], lt, li, lj, hint);
    const typename Rt::Vertex_handle v = rt.insert(points[i], lt, c, li, lj);
    if (v != typename Rt::Vertex_handle()) {
      v->info() = infos[i];
      hint = v->cell();
    } else {
      hint = c;
    }
  }
}

// One triangulation per slab: the direct classification, kept between attempts.
class DirectSlab {
 public:
  void insert(const std::vector<CopyPoint>& points) { insert_with_checkpoints(rt_, points); }
  // Sets present[i] for every base point i that is a vertex now.
  void mark_present(std::vector<uint8_t>& present) const {
    for (auto v = rt_.finite_vertices_begin(); v != rt_.finite_vertices_end(); ++v)
      if (v->info().shift == 0) present[v->info().base] = 1;
  }
  std::vector<int64_t> count(const PaddedTriangulationInput& in, const Window& win) const {
    return owned_per_chunk(rt_, in, win);
  }
  void extract(const PaddedTriangulationInput& in, const Window& win, const OmittedCopies& omitted,
               PaddedTriangulation& out, RawCell* cells, const std::vector<int64_t>& offset) {
    // The classifier's cached flags belong to one attempt (new cells start cleared).
    if (extracted_)
      for (auto c = rt_.all_cells_begin(); c != rt_.all_cells_end(); ++c) c->info().bits = 0;
    extracted_ = true;
    ::ebcs::extract(
        rt_, in, win, omitted,
        [&] { return DirectClassifier<RtSeq>(rt_, &out.base_vertex_in_alpha); }, out, cells,
        offset);
  }

 private:
  RtSeq rt_;
  bool extracted_ = false;
};

// The reference rebuilds at every extraction (Fixed_alpha_shape_3 takes over its
// triangulation; it is for tests only), inserting the same batches in the same order as
// DirectSlab, so that ties (identical points: which copy stays) are decided alike.
class ReferenceSlab {
 public:
  void insert(const std::vector<CopyPoint>& points) { batches_.push_back(points); }
  void mark_present(std::vector<uint8_t>& present) const {
    RtRef rt;
    for (const auto& b : batches_) rt.insert(b.begin(), b.end());
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
      if (v->info().shift == 0) present[v->info().base] = 1;
  }
  // The alpha shape is built by count() and kept until extract() is done with it.
  std::vector<int64_t> count(const PaddedTriangulationInput& in, const Window& win) {
    RtRef rt;
    for (const auto& b : batches_) rt.insert(b.begin(), b.end());
    Timer t_alpha;
    alpha_ = std::make_unique<Alpha>(rt, 0);
    alpha_seconds_ = t_alpha.seconds();
    return owned_per_chunk(*alpha_, in, win);
  }
  void extract(const PaddedTriangulationInput& in, const Window& win, const OmittedCopies& omitted,
               PaddedTriangulation& out, RawCell* cells, const std::vector<int64_t>& offset) {
    out.alpha_seconds = alpha_seconds_;
    const Alpha& alpha = *alpha_;
    ::ebcs::extract(
        alpha, in, win, omitted, [&] { return ReferenceClassifier(alpha); }, out, cells, offset);
    alpha_.reset();
  }

 private:
  std::vector<std::vector<CopyPoint>> batches_;
  std::unique_ptr<Alpha> alpha_;
  double alpha_seconds_ = 0;
};

}  // namespace

struct PaddedTriangulator::Impl {
  virtual ~Impl() = default;
  // Inserts, into every slab, the copies its window gains when the padding grows to `padding`.
  virtual void grow(double padding) = 0;
  virtual PaddedTriangulation extract() = 0;

  explicit Impl(const PaddedTriangulationInput& input)
      : in(input), slabs(std::max(1, input.slabs)),
        omitted(input.position, input.weight, input.period) {}
  Window window(int s, double pad) const {
    return {in.period * s / slabs, in.period * (s + 1) / slabs, pad};
  }

  // The caller's points, read where they are (a copy was 32 bytes a point for as long as the
  // triangulation lived); in.padding and in.slabs are the caller's first request only.
  const PaddedTriangulationInput& in;
  double padding = 0;  // the current padding (nothing inserted yet)
  int slabs = 1;
  OmittedCopies omitted;
  int64_t points_inserted = 0;
  double insert_seconds = 0;
};

namespace {

// The base period cut into slabs along z, each triangulated with its own padding, all in
// parallel; a cell belongs to the slab of its lowest-rank (unshifted) vertex.
template <class Slab>
class SlabbedImpl final : public PaddedTriangulator::Impl {
 public:
  explicit SlabbedImpl(const PaddedTriangulationInput& input) : Impl(input), slabs_(size_t(slabs)) {}

  // The first growth inserts each slab's own part of the base period, then (once it is known
  // which of those points are hidden) the padding bands without the hidden points: a point
  // hidden among some of the points is hidden among all (and so are its copies), and a
  // hidden point never conflicts with a cell unless a vertex-to-be does as well (at the
  // cell's orthocentre, some non-hidden point has no greater power), which is inserted or
  // checked as a left-out copy (omitted_copies.h). So this changes no owned cell.
  void grow(double padding) override {
    Timer t;
    std::vector<int64_t> count(slabs_.size(), 0);
    if (points_inserted == 0) {
      tbb::parallel_for(0, int(slabs_.size()), [&](int s) {
        const Window w = window(s, 0);
        const auto points = band(in, 0, 0, w.a, w.b);
        slabs_[s].insert(points);
        count[s] = int64_t(points.size());
      });
      std::vector<uint8_t> present(in.position.size(), 0);
      for (const Slab& slab : slabs_) slab.mark_present(present);
      hidden_.assign(in.position.size(), 0);
      for (size_t i = 0; i < present.size(); ++i) hidden_[i] = !present[i];
    }
    const double from = points_inserted == 0 ? 0 : this->padding;
    tbb::parallel_for(0, int(slabs_.size()), [&](int s) {
      const Window w0 = window(s, from), w1 = window(s, padding);
      const auto points =
          band(in, w0.a - w0.pad, w0.b + w0.pad, w1.a - w1.pad, w1.b + w1.pad, &hidden_);
      slabs_[s].insert(points);
      count[s] += int64_t(points.size());
    });
    for (int64_t c : count) points_inserted += c;
    this->padding = padding;
    insert_seconds += t.seconds();
  }

  PaddedTriangulation extract() override {
    Timer t;
    // Two passes over every slab: the cells each chunk extracts are counted, then written
    // straight into one array (in slab and chunk order). Extracting into pieces and
    // concatenating them held the cells twice: the triangulation stage's peak.
    const size_t ns = slabs_.size();
    std::vector<std::vector<int64_t>> offset(ns);
    tbb::parallel_for(0, int(ns), [&](int s) {
      offset[size_t(s)] = slabs_[size_t(s)].count(in, window(s, padding));
    });
    int64_t total = 0;
    for (auto& o : offset) {  // counts -> offsets into the one array
      o.push_back(0);
      for (int64_t& x : o) {
        const int64_t c = x;
        x = total;
        total += c;
      }
    }
    std::vector<RawCell> cells(static_cast<size_t>(total));
    std::vector<PaddedTriangulation> part(ns);
    tbb::parallel_for(0, int(ns), [&](int s) {
      part[s].base_vertex_present.assign(in.position.size(), 0);
      part[s].base_vertex_in_alpha.assign(in.position.size(), 0);
      slabs_[s].extract(in, window(s, padding), omitted, part[s], cells.data(), offset[s]);
    });
    PaddedTriangulation out = std::move(part[0]);
    out.cells = std::move(cells);
    for (size_t s = 1; s < part.size(); ++s) {
      const PaddedTriangulation& p = part[s];
      for (size_t i = 0; i < p.base_vertex_present.size(); ++i) {
        out.base_vertex_present[i] |= p.base_vertex_present[i];
        out.base_vertex_in_alpha[i] |= p.base_vertex_in_alpha[i];
      }
      out.padding_sufficient = out.padding_sufficient && p.padding_sufficient;
      out.cells_failing_padding += p.cells_failing_padding;
      out.finite_cells_total += p.finite_cells_total;
      out.degenerate = out.degenerate || p.degenerate;
      out.padding_needed = std::max(out.padding_needed, p.padding_needed);
      out.alpha_seconds = std::max(out.alpha_seconds, p.alpha_seconds);
      out.vertex_seconds = std::max(out.vertex_seconds, p.vertex_seconds);
    }
    out.points_inserted = points_inserted;
    out.insert_seconds = insert_seconds;
    out.extract_seconds = t.seconds() - out.alpha_seconds;
    return out;
  }

 private:
  std::vector<Slab> slabs_;
  std::vector<uint8_t> hidden_;  // base points hidden among their own slab's part
};

}  // namespace

PaddedTriangulator::PaddedTriangulator(const PaddedTriangulationInput& input) {
  if (input.reference_alpha_shape || g_reference_alpha_shape.load())
    impl_ = std::make_unique<SlabbedImpl<ReferenceSlab>>(input);
  else
    impl_ = std::make_unique<SlabbedImpl<DirectSlab>>(input);
  impl_->grow(input.padding);
}

PaddedTriangulator::~PaddedTriangulator() = default;

void PaddedTriangulator::extend_padding(double padding) {
  if (padding > impl_->padding) impl_->grow(padding);
}

PaddedTriangulation PaddedTriangulator::extract() { return impl_->extract(); }

double PaddedTriangulator::padding() const { return impl_->padding; }

PaddedTriangulation triangulate_padded(const PaddedTriangulationInput& input) {
  return PaddedTriangulator(input).extract();
}

bool set_reference_alpha_shape(bool on) { return g_reference_alpha_shape.exchange(on); }
int64_t bare_regular_triangulation(const std::vector<std::array<double, 3>>& position,
                                   const std::vector<double>& weight) {
  std::vector<Wp> pts;
  pts.reserve(position.size());
  for (size_t i = 0; i < position.size(); ++i)
    pts.emplace_back(P3(position[i][0], position[i][1], position[i][2]), weight[i]);
  CGAL::Regular_triangulation_3<K> rt(pts.begin(), pts.end());
  return int64_t(rt.number_of_finite_cells());
}

}  // namespace ebcs
