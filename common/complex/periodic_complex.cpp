#include "common/complex/periodic_complex.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "common/complex/padded_triangulation.h"
#include "common/lift/lift.h"
#include "common/util/random.h"
#include "common/util/timer.h"

namespace ebcs {
namespace {

// A simplex of the periodic triangulation: ascending ranks and, per vertex, the period shift
// relative to the first vertex, packed so that lexicographic order on (a, b) is the canonical
// order (ranks first, then shifts).
struct Key {
  uint64_t a = 0, b = 0;
  bool operator<(const Key& o) const { return a < o.a || (a == o.a && b < o.b); }
  bool operator==(const Key& o) const { return a == o.a && b == o.b; }
};

inline uint64_t shift_byte(int s) { return uint64_t(s + 128) & 0xff; }

// Ranks < 2^31; shifts in [-127, 127].
Key edge_key(const int32_t* r, const int8_t* s) {
  return {(uint64_t(r[0]) << 32) | uint64_t(r[1]), shift_byte(s[1] - s[0])};
}
Key triangle_key(const int32_t* r, const int8_t* s) {
  return {(uint64_t(r[0]) << 32) | uint64_t(r[1]),
          (uint64_t(r[2]) << 32) | (shift_byte(s[1] - s[0]) << 8) | shift_byte(s[2] - s[0])};
}
// Tetrahedra need four ranks: 31 + 31 bits in `a`, and the last two (31 bits each) plus
// shifts do not fit in `b`; they use TetKey instead.
struct TetKey {
  uint64_t a = 0, b = 0, c = 0;
  bool operator<(const TetKey& o) const {
    return a < o.a || (a == o.a && (b < o.b || (b == o.b && c < o.c)));
  }
};
TetKey tet_key(const int32_t* r, const int8_t* s) {
  return {(uint64_t(r[0]) << 32) | uint64_t(r[1]), (uint64_t(r[2]) << 32) | uint64_t(r[3]),
          (shift_byte(s[1] - s[0]) << 16) | (shift_byte(s[2] - s[0]) << 8) | shift_byte(s[3] - s[0])};
}

struct FaceRecord {
  Key key;
  int32_t cell;    // index into the owned cells
  uint8_t local;   // the facet opposite this vertex of the cell
  uint8_t in_alpha;
  bool operator<(const FaceRecord& o) const {
    return key < o.key || (key == o.key && cell < o.cell);
  }
};
struct EdgeRecord {
  Key key;
  int32_t cell;   // index into the owned cells
  uint8_t local;  // the cell's edge kEdgeVerts[local]
  uint8_t in_alpha;
  bool operator<(const EdgeRecord& o) const { return key < o.key; }
};

const int kEdgeVerts[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
// kEdgeIndex[a][b]: which of a cell's six edges joins its vertices a and b.
const int kEdgeIndex[4][4] = {{-1, 0, 1, 2}, {0, -1, 3, 4}, {1, 3, -1, 5}, {2, 4, 5, -1}};

struct Attempt {
  PaddedTriangulation raw;
  std::vector<FaceRecord> faces;
  bool consistent = false;
  std::string problem;
};

}  // namespace

Complex build_periodic_complex(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& theta,
                               const std::vector<double>& radius, double theta_scale,
                               const BBox& box, const PeriodicComplexOptions& options,
                               PeriodicComplexReport* report) {
  Timer total;
  PeriodicComplexReport local_report;
  PeriodicComplexReport& rep = report ? *report : local_report;
  const size_t n = x.size();
  if (y.size() != n || theta.size() != n || radius.size() != n)
    throw std::invalid_argument("build_periodic_complex: array lengths differ");
  if (n < 4) throw std::invalid_argument("build_periodic_complex: need at least 4 samples");
  if (n >= (size_t(1) << 30)) throw std::invalid_argument("build_periodic_complex: too many samples");
  const double L = kTwoPi * theta_scale;

  // Canonical rank: lexicographic lifted position (then sample index), so the complex does
  // not depend on the order of the samples.
  Timer t;
  std::vector<std::array<double, 3>> lifted(n);
  for (size_t i = 0; i < n; ++i) lifted[i] = {x[i], y[i], theta_scale * wrap_theta(theta[i])};
  std::vector<int64_t> rank_to_sample(n);
  std::iota(rank_to_sample.begin(), rank_to_sample.end(), 0);
  tbb::parallel_sort(rank_to_sample.begin(), rank_to_sample.end(), [&](int64_t a, int64_t b) {
    return lifted[a] < lifted[b] || (lifted[a] == lifted[b] && a < b);
  });

  PaddedTriangulationInput in;
  in.period = L;
  in.num_samples = int32_t(n);
  in.parallel = options.parallel;
  in.position.reserve(n + 4096);
  in.weight.reserve(n + 4096);
  for (size_t r = 0; r < n; ++r) {
    in.position.push_back(lifted[rank_to_sample[r]]);
    double rr = radius[rank_to_sample[r]];
    in.weight.push_back(rr * rr);
  }

  // Frame: weight-0 points beyond the pose box, periodic like the samples, in two layers.
  // Inner layer: a circle a margin outside the box's corners, points about a margin apart
  // around it and along z, jittered by a deterministic hash so the set is in general
  // position. Outer layer: eight vertical lines at the corners of an octagon around it, which
  // form the convex hull. Their hull facets are exactly planar vertical strips (points of two
  // lines share x and y exactly, so every quadruple on them is exactly coplanar whatever the
  // z rounding of shifted copies), which the triangulation treats consistently period after
  // period; a hull made of jittered points would instead be full of slivers whose
  // orthospheres reach over whole periods.
  {
    const double w = box.xmax - box.xmin, h = box.ymax - box.ymin;
    const double m = options.frame_margin_fraction * std::max(w, h);
    const double cxm = 0.5 * (box.xmin + box.xmax), cym = 0.5 * (box.ymin + box.ymax);
    const double R = 0.5 * std::hypot(w, h) + m;
    const int na = std::max(8, int(std::ceil(kTwoPi * R / m)));
    const int nz = std::max(4, int(std::ceil(L / m)));
    const CounterRandom jitter(0x5eed);
    uint64_t counter = 0;
    for (int iz = 0; iz < nz; ++iz) {
      for (int ia = 0; ia < na; ++ia) {
        const uint64_t c = counter++;
        const double rr = R + 0.25 * m * jitter.uniform(c, 0);
        const double a = kTwoPi * (ia + 0.5 * (iz % 2) + 0.2 * jitter.uniform(c, 1)) / na;
        const double z = (iz + 0.5 + 0.4 * (jitter.uniform(c, 2) - 0.5)) * (L / nz);
        in.position.push_back({cxm + rr * std::cos(a), cym + rr * std::sin(a), z});
        in.weight.push_back(0);
      }
    }
    const double R_hull = (R + 1.25 * m) / std::cos(kTwoPi / 16);
    for (int line = 0; line < 8; ++line) {
      const double a = kTwoPi * (line + 0.5) / 8;
      for (int iz = 0; iz < nz; ++iz) {
        const uint64_t c = counter++;
        const double z = (iz + 0.5 + 0.4 * (jitter.uniform(c, 2) - 0.5)) * (L / nz);
        in.position.push_back({cxm + R_hull * std::cos(a), cym + R_hull * std::sin(a), z});
        in.weight.push_back(0);
      }
    }
    rep.frame_points = int64_t(in.position.size() - n);
  }
  const int32_t num_base = int32_t(in.position.size());
  rep.timings["lift"] = t.seconds();

  Attempt att;
  double padding = options.initial_padding_fraction * L;
  for (int attempt = 0;; ++attempt) {
    Timer ta;
    in.padding = padding;
    att = Attempt();
    att.raw = triangulate_padded(in);
    rep.timings["triangulation"] += ta.seconds();
    rep.timings["cgal_insert"] += att.raw.insert_seconds;
    rep.timings["cgal_alpha_shape"] += att.raw.alpha_seconds;
    rep.timings["cgal_extract"] += att.raw.extract_seconds;
    rep.padding_attempts = attempt + 1;
    if (att.raw.degenerate) {
      throw std::runtime_error(
          "the theta period is too short for the sample density: a simplex joins a sample to "
          "its own shifted copy (raise --theta-scale or the sample count)");
    }
    if (att.raw.padding_sufficient) {
      Timer tf;
      // Every finite triangle of an owned cell, canonicalised. Infinite facets (those with
      // CGAL's infinite vertex) are not simplices of the finite complex.
      const auto& cells = att.raw.cells;
      att.faces.reserve(cells.size() * 4);
      for (size_t ci = 0; ci < cells.size(); ++ci) {
        const RawCell& c = cells[ci];
        for (int j = 0; j < 4; ++j) {
          int32_t r[3];
          int8_t s[3];
          int k = 0;
          for (int v = 0; v < 4; ++v)
            if (v != j) r[k] = c.rank[v], s[k] = c.shift[v], ++k;
          if (r[2] == kInfiniteRank) continue;
          att.faces.push_back({triangle_key(r, s), int32_t(ci), uint8_t(j), uint8_t((c.facet_in_alpha >> j) & 1)});
        }
      }
      tbb::parallel_sort(att.faces.begin(), att.faces.end());
      att.consistent = true;
      for (size_t i = 0; i < att.faces.size();) {
        size_t j = i;
        while (j < att.faces.size() && att.faces[j].key == att.faces[i].key) ++j;
        if (j - i != 2) {
          att.consistent = false;
          att.problem = "a triangle with " + std::to_string(j - i) + " cofaces";
          break;
        }
        i = j;
      }
      rep.timings["faces"] += tf.seconds();
      if (att.consistent) break;
    }
    if (padding >= 2 * L)
      throw std::runtime_error("could not build a consistent periodic triangulation even with "
                               "two whole copies on each side (" +
                               (att.raw.padding_sufficient ? att.problem
                                                           : std::to_string(att.raw.cells_failing_padding) +
                                                                 " cells reach beyond the padding") +
                               "); are the samples far too sparse?");
    // Next padding: what the failing cells reached, with a margin (cells change when the
    // padding grows, so at least a 1.5x step), capped at two whole periods.
    padding = std::min(std::max(1.5 * padding, 1.1 * att.raw.padding_needed), 2 * L);
  }
  rep.padding = padding;
  rep.points_inserted = att.raw.points_inserted;

  Timer tb;
  const auto& cells = att.raw.cells;
  auto has_frame = [&](const int32_t* r, int k) {
    for (int i = 0; i < k; ++i)
      if (r[i] >= int32_t(n)) return true;
    return false;
  };

  Complex cx;
  cx.theta_scale = theta_scale;
  cx.period = L;

  // Vertices: present samples in rank order, then the frame (sample index -1). A frame
  // point is a free pose, so nothing with a frame vertex is ever in A.
  std::vector<int32_t> rank_to_vertex(num_base, -1);
  int64_t present_samples = 0;
  for (int32_t r = 0; r < num_base; ++r) {
    if (!att.raw.base_vertex_present[r]) continue;
    const bool frame = r >= int32_t(n);
    present_samples += !frame;
    rank_to_vertex[r] = int32_t(cx.vertex_position.size());
    cx.vertex_position.push_back(in.position[r]);
    cx.vertex_radius.push_back(std::sqrt(in.weight[r]));
    cx.vertex_sample.push_back(frame ? -1 : rank_to_sample[r]);
    cx.vertex_in_alpha.push_back(frame ? 0 : att.raw.base_vertex_in_alpha[r]);
  }
  rep.hidden_samples = int64_t(n) - present_samples;

  // Tetrahedra: owned finite cells, sorted canonically.
  std::vector<std::pair<TetKey, int32_t>> tets;
  for (size_t ci = 0; ci < cells.size(); ++ci) {
    const RawCell& c = cells[ci];
    if (c.rank[3] != kInfiniteRank) tets.push_back({tet_key(c.rank.data(), c.shift.data()), int32_t(ci)});
  }
  tbb::parallel_sort(tets.begin(), tets.end(),
                     [](const auto& p, const auto& q) { return p.first < q.first; });
  std::vector<int32_t> cell_to_tet(cells.size(), kOutside);
  cx.tetrahedra.resize(tets.size());
  cx.tetrahedron_shift.resize(tets.size());
  cx.tetrahedron_in_alpha.resize(tets.size());
  for (size_t t2 = 0; t2 < tets.size(); ++t2) {
    const RawCell& c = cells[tets[t2].second];
    cell_to_tet[tets[t2].second] = int32_t(t2);
    for (int v = 0; v < 4; ++v) {
      cx.tetrahedra[t2][v] = rank_to_vertex[c.rank[v]];
      cx.tetrahedron_shift[t2][v] = int8_t(c.shift[v] - c.shift[0]);
    }
    cx.tetrahedron_in_alpha[t2] = c.cell_in_alpha && !has_frame(c.rank.data(), 4);
  }

  // Triangles: each face key appears exactly twice (checked above). Boundary relations are
  // filled straight from the records: cell_face[cell][j] is the triangle opposite vertex j.
  std::vector<std::array<int32_t, 4>> cell_face(cells.size(), {-1, -1, -1, -1});
  std::vector<int32_t> tri_record;  // the first record of each triangle
  tri_record.reserve(att.faces.size() / 2);
  for (size_t i = 0; i < att.faces.size(); i += 2) {
    const FaceRecord& f = att.faces[i];
    const int32_t t = int32_t(cx.triangles.size());
    cell_face[f.cell][f.local] = t;
    cell_face[att.faces[i + 1].cell][att.faces[i + 1].local] = t;
    tri_record.push_back(int32_t(i));
    int32_t r[3] = {int32_t(f.key.a >> 32), int32_t(f.key.a & 0xffffffff), int32_t(f.key.b >> 32)};
    int8_t s1 = int8_t(int((f.key.b >> 8) & 0xff) - 128), s2 = int8_t(int(f.key.b & 0xff) - 128);
    cx.triangles.push_back({rank_to_vertex[r[0]], rank_to_vertex[r[1]], rank_to_vertex[r[2]]});
    cx.triangle_shift.push_back({0, s1, s2});
    cx.triangle_in_alpha.push_back((f.in_alpha | att.faces[i + 1].in_alpha) && !has_frame(r, 3));
    int32_t c0 = cell_to_tet[f.cell], c1 = cell_to_tet[att.faces[i + 1].cell];
    if (c1 < c0) std::swap(c0, c1);  // kOutside (-1) first
    cx.triangle_cofaces.push_back({c0, c1});
  }

  // Edges of all owned cells, deduplicated.
  std::vector<EdgeRecord> edges;
  edges.reserve(cells.size() * 6);
  for (size_t ci = 0; ci < cells.size(); ++ci) {
    const RawCell& c = cells[ci];
    for (int e = 0; e < 6; ++e) {
      int a = kEdgeVerts[e][0], b = kEdgeVerts[e][1];
      if (c.rank[b] == kInfiniteRank) continue;
      int32_t r[2] = {c.rank[a], c.rank[b]};
      int8_t s[2] = {c.shift[a], c.shift[b]};
      edges.push_back({edge_key(r, s), int32_t(ci), uint8_t(e), uint8_t((c.edge_in_alpha >> e) & 1)});
    }
  }
  tbb::parallel_sort(edges.begin(), edges.end());
  std::vector<std::array<int32_t, 6>> cell_edge(cells.size(), {-1, -1, -1, -1, -1, -1});
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    uint8_t in_alpha = 0;
    const int32_t index = int32_t(cx.edges.size());
    while (j < edges.size() && edges[j].key == edges[i].key) {
      cell_edge[edges[j].cell][edges[j].local] = index;
      in_alpha |= edges[j++].in_alpha;
    }
    int32_t r[2] = {int32_t(edges[i].key.a >> 32), int32_t(edges[i].key.a & 0xffffffff)};
    cx.edges.push_back({rank_to_vertex[r[0]], rank_to_vertex[r[1]]});
    cx.edge_shift.push_back({0, int8_t(int(edges[i].key.b & 0xff) - 128)});
    cx.edge_in_alpha.push_back(in_alpha && !has_frame(r, 2));
    i = j;
  }
  for (const auto& e : cx.edges)
    if (e[0] < 0 || e[1] < 0) throw std::runtime_error("periodic triangulation: edge to a hidden vertex");

  // Boundary relations. A triangle's vertices are its first cell's vertices other than the
  // facet's opposite vertex, in the same (rank) order, so the edge opposite its vertex k is
  // the cell edge joining the other two.
  cx.triangle_edges.resize(cx.triangles.size());
  for (size_t t = 0; t < cx.triangles.size(); ++t) {
    const FaceRecord& f = att.faces[tri_record[t]];
    int pos[3], m = 0;
    for (int v = 0; v < 4; ++v)
      if (v != f.local) pos[m++] = v;
    static const int kOther[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    for (int k = 0; k < 3; ++k) {
      const int32_t e = cell_edge[f.cell][kEdgeIndex[pos[kOther[k][0]]][pos[kOther[k][1]]]];
      if (e < 0) throw std::runtime_error("periodic triangulation: missing edge");
      cx.triangle_edges[t][k] = e;
    }
  }
  cx.tetrahedron_triangles.resize(cx.tetrahedra.size());
  for (size_t t = 0; t < cx.tetrahedra.size(); ++t) {
    for (int k = 0; k < 4; ++k) {
      const int32_t f = cell_face[tets[t].second][k];
      if (f < 0) throw std::runtime_error("periodic triangulation: missing triangle");
      cx.tetrahedron_triangles[t][k] = f;
    }
  }
  rep.timings["assemble"] = tb.seconds();

  rep.euler_whole = cx.euler_characteristic();
  rep.timings["total"] = total.seconds();
  return cx;
}

}  // namespace ebcs
