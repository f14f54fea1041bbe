#include "common/complex/periodic_assembly.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <stdexcept>

namespace ebcs {
namespace {

constexpr int kEdgeVerts[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr int32_t kBucketGrain = 2048;

// Counting sort of records into buckets. for_each(i, put) calls put(bucket, record) for every
// record of item i; it is called twice per item (count, then place), so it must be pure.
// Items are split into contiguous slices counted and placed in parallel; within a bucket,
// records keep item order whatever the number of slices, so the result never depends on it.
template <class Record, class ForEach>
void bucket_records(size_t num_items, int32_t num_buckets, ForEach for_each,
                    std::vector<int64_t>& offset, std::vector<Record>& out) {
  const size_t slices = std::clamp<size_t>(size_t(tbb::this_task_arena::max_concurrency()), 1,
                                           std::max<size_t>(1, num_items / 4096));
  const size_t nb = size_t(num_buckets);
  std::vector<int64_t> cursor(slices * nb, 0);  // per slice: count, then next position
  const auto slice_range = [&](size_t s) {
    return std::make_pair(num_items * s / slices, num_items * (s + 1) / slices);
  };
  tbb::parallel_for(size_t(0), slices, [&](size_t s) {
    int64_t* count = cursor.data() + s * nb;
    const auto [first, last] = slice_range(s);
    for (size_t i = first; i < last; ++i)
      for_each(i, [&](int32_t b, const Record&) { ++count[b]; });
  });
  offset.assign(nb + 1, 0);
  int64_t running = 0;
  for (size_t b = 0; b < nb; ++b) {
    offset[b] = running;
    for (size_t s = 0; s < slices; ++s) {
      const int64_t c = cursor[s * nb + b];
      cursor[s * nb + b] = running;
      running += c;
    }
  }
  offset[nb] = running;
  out.resize(size_t(running));
  tbb::parallel_for(size_t(0), slices, [&](size_t s) {
    int64_t* next = cursor.data() + s * nb;
    const auto [first, last] = slice_range(s);
    for (size_t i = first; i < last; ++i)
      for_each(i, [&](int32_t b, const Record& r) { out[size_t(next[b]++)] = r; });
  });
}

// body(b) for every bucket, in parallel; buckets are independent.
template <class Body>
void for_each_bucket(int32_t num_buckets, Body body) {
  tbb::parallel_for(tbb::blocked_range<int32_t>(0, num_buckets, kBucketGrain),
                    [&](const tbb::blocked_range<int32_t>& r) {
                      for (int32_t b = r.begin(); b != r.end(); ++b) body(b);
                    });
}

// Exclusive prefix sum of per-bucket counts.
std::vector<int64_t> prefix(const std::vector<int64_t>& count) {
  std::vector<int64_t> off(count.size() + 1, 0);
  for (size_t b = 0; b < count.size(); ++b) off[b + 1] = off[b] + count[b];
  return off;
}

bool same_face(const FaceRecord& a, const FaceRecord& b) {
  return a.r1 == b.r1 && a.r2 == b.r2 && a.s1 == b.s1 && a.s2 == b.s2;
}
bool face_less(const FaceRecord& a, const FaceRecord& b) {
  if (a.r1 != b.r1) return a.r1 < b.r1;
  if (a.r2 != b.r2) return a.r2 < b.r2;
  if (a.s1 != b.s1) return a.s1 < b.s1;
  if (a.s2 != b.s2) return a.s2 < b.s2;
  return a.cell < b.cell;
}

// An edge record: the upper rank, the shift of its vertex relative to the lower (biased by
// 128 into a byte), and the in-A flag in the lowest bit, so that sorting the packed values
// sorts by (rank, shift) and deduplicating compares value >> 1.
uint64_t edge_value(int32_t r1, int shift, unsigned in_alpha) {
  return (uint64_t(r1) << 9) | (uint64_t(shift + 128) << 1) | in_alpha;
}
uint64_t edge_search_key(int32_t r1, int shift) { return edge_value(r1, shift, 0) >> 1; }

}  // namespace

MatchedFaces match_faces(const std::vector<RawCell>& cells, int32_t num_ranks) {
  MatchedFaces m;
  bucket_records<FaceRecord>(
      cells.size(), num_ranks,
      [&](size_t ci, auto&& put) {
        const RawCell& c = cells[ci];
        for (int j = 0; j < 4; ++j) {
          // A facet with CGAL's infinite vertex (last in rank order) is not a simplex.
          if (j != 3 && c.rank[3] == kInfiniteRank) continue;
          int v[3], k = 0;
          for (int i = 0; i < 4; ++i)
            if (i != j) v[k++] = i;
          put(c.rank[v[0]], FaceRecord{c.rank[v[1]], c.rank[v[2]], int32_t(ci),
                                       int8_t(c.shift[v[1]] - c.shift[v[0]]),
                                       int8_t(c.shift[v[2]] - c.shift[v[0]]), uint8_t(j),
                                       uint8_t((c.facet_in_alpha >> j) & 1)});
        }
      },
      m.offset, m.records);
  std::atomic<bool> ok{true};
  for_each_bucket(num_ranks, [&](int32_t b) {
    FaceRecord* f = m.records.data() + m.offset[b];
    const int64_t n = m.offset[b + 1] - m.offset[b];
    std::sort(f, f + n, face_less);
    if (n % 2 != 0) ok = false;
    for (int64_t i = 0; i + 1 < n && ok; i += 2)
      if (!same_face(f[i], f[i + 1]) || (i + 2 < n && same_face(f[i + 1], f[i + 2]))) ok = false;
  });
  m.consistent = ok;
  if (!m.consistent) {
    // Name the first offending triangle (in canonical order) by its coface count.
    for (int32_t b = 0; b < num_ranks && m.problem.empty(); ++b) {
      const FaceRecord* f = m.records.data() + m.offset[b];
      const int64_t n = m.offset[b + 1] - m.offset[b];
      for (int64_t i = 0; i < n;) {
        int64_t j = i;
        while (j < n && same_face(f[j], f[i])) ++j;
        if (j - i != 2) {
          m.problem = "a triangle with " + std::to_string(j - i) + " cofaces";
          break;
        }
        i = j;
      }
    }
  }
  return m;
}

namespace {

// The steps of assemble_periodic_complex over one set of owned cells and matched faces; each
// fills its part of `cx` (and the indices the later steps use), buckets in parallel.
struct Assembly {
  Assembly(std::vector<RawCell>& cells, MatchedFaces& faces,
           const std::vector<int32_t>& rank_to_vertex, int32_t num_samples, Complex& cx)
      : cells(cells), faces(faces), rank_to_vertex(rank_to_vertex), num_samples(num_samples),
        cx(cx) {}

  // Let go of as soon as no later step reads them (release_cells, release_faces_and_records).
  std::vector<RawCell>& cells;
  MatchedFaces& faces;
  const std::vector<int32_t>& rank_to_vertex;
  int32_t num_samples;
  Complex& cx;
  int32_t nb = int32_t(faces.offset.size() - 1);
  std::vector<int32_t> cell_to_tet;                 // owned cell -> tetrahedron (kOutside: none)
  std::vector<int64_t> tri_count, tri_offset;       // triangles per bucket, and where they start
  std::vector<int64_t> edge_offset, edge_count, edge_index;  // edge records per bucket
  std::vector<uint64_t> edge_rec;

  int32_t vertex(int32_t r) const { return rank_to_vertex[size_t(r)]; }

  void tetrahedra() {
    // Tetrahedra: the owned finite cells, bucketed by their lowest (unshifted) rank.
    std::vector<int64_t> tet_offset;
    std::vector<int32_t> tet_cell;
    bucket_records<int32_t>(
        cells.size(), nb,
        [&](size_t ci, auto&& put) {
          if (cells[ci].rank[3] != kInfiniteRank) put(cells[ci].rank[0], int32_t(ci));
        },
        tet_offset, tet_cell);
    const auto tet_less = [&](int32_t a, int32_t b) {
      const RawCell& p = cells[a];
      const RawCell& q = cells[b];
      for (int k = 1; k < 4; ++k)
        if (p.rank[k] != q.rank[k]) return p.rank[k] < q.rank[k];
      for (int k = 1; k < 4; ++k)
        if (p.shift[k] - p.shift[0] != q.shift[k] - q.shift[0])
          return p.shift[k] - p.shift[0] < q.shift[k] - q.shift[0];
      return false;
    };
    const size_t T = tet_cell.size();
    cell_to_tet.assign(cells.size(), kOutside);
    cx.tetrahedra.resize(T);
    cx.tetrahedron_shift.resize(T);
    cx.tetrahedron_in_alpha.resize(T);
    cx.tetrahedron_triangles.assign(T, {-1, -1, -1, -1});
    for_each_bucket(nb, [&](int32_t b) {
      int32_t* t = tet_cell.data() + tet_offset[b];
      std::sort(t, tet_cell.data() + tet_offset[b + 1], tet_less);
      for (int64_t i = tet_offset[b]; i < tet_offset[b + 1]; ++i) {
        const RawCell& c = cells[tet_cell[i]];
        cell_to_tet[tet_cell[i]] = int32_t(i);
        for (int v = 0; v < 4; ++v) {
          cx.tetrahedra[i][v] = vertex(c.rank[v]);
          cx.tetrahedron_shift[i][v] = int8_t(c.shift[v] - c.shift[0]);
        }
        cx.tetrahedron_in_alpha[i] = c.cell_in_alpha && c.rank[3] < num_samples;
      }
    });
  }

  void triangles() {
    // Triangles: consecutive record pairs of each bucket (match_faces checked the pairing).
    tri_count.assign(nb, 0);
    for (int32_t b = 0; b < nb; ++b) tri_count[b] = (faces.offset[b + 1] - faces.offset[b]) / 2;
    tri_offset = prefix(tri_count);
    const size_t F = size_t(tri_offset.back());
    cx.triangles.resize(F);
    cx.triangle_shift.resize(F);
    cx.triangle_in_alpha.resize(F);
    cx.triangle_cofaces.resize(F);
    for_each_bucket(nb, [&](int32_t b) {
      const FaceRecord* f = faces.records.data() + faces.offset[b];
      for (int64_t k = 0; k < tri_count[b]; ++k) {
        const FaceRecord& p = f[2 * k];
        const FaceRecord& q = f[2 * k + 1];
        const int64_t t = tri_offset[b] + k;
        cx.triangles[t] = {vertex(b), vertex(p.r1), vertex(p.r2)};
        cx.triangle_shift[t] = {0, p.s1, p.s2};
        cx.triangle_in_alpha[t] = (p.in_alpha | q.in_alpha) && p.r2 < num_samples;
        int32_t c0 = cell_to_tet[p.cell], c1 = cell_to_tet[q.cell];
        if (c1 < c0) std::swap(c0, c1);  // kOutside (-1) first
        cx.triangle_cofaces[t] = {c0, c1};
        // Each (cell, local) slot belongs to exactly one record: no two buckets write it.
        for (const FaceRecord* r : {&p, &q})
          if (cell_to_tet[r->cell] != kOutside)
            cx.tetrahedron_triangles[cell_to_tet[r->cell]][r->local] = int32_t(t);
      }
    });
  }

  void edges() {
    // Edges: every finite edge of every owned cell, deduplicated per bucket.
    bucket_records<uint64_t>(
        cells.size(), nb,
        [&](size_t ci, auto&& put) {
          const RawCell& c = cells[ci];
          for (int e = 0; e < 6; ++e) {
            const int a = kEdgeVerts[e][0], b = kEdgeVerts[e][1];
            if (c.rank[b] == kInfiniteRank) continue;
            put(c.rank[a],
                edge_value(c.rank[b], c.shift[b] - c.shift[a], (c.edge_in_alpha >> e) & 1));
          }
        },
        edge_offset, edge_rec);
    edge_count.assign(nb, 0);
    for_each_bucket(nb, [&](int32_t b) {
      uint64_t* e = edge_rec.data() + edge_offset[b];
      const int64_t n = edge_offset[b + 1] - edge_offset[b];
      std::sort(e, e + n);
      int64_t u = 0;  // unique values so far, with the in-A bits ORed
      for (int64_t i = 0; i < n; ++i) {
        if (u > 0 && (e[u - 1] >> 1) == (e[i] >> 1))
          e[u - 1] |= e[i] & 1;
        else
          e[u++] = e[i];
      }
      edge_count[b] = u;
    });
    edge_index = prefix(edge_count);
    const size_t E = size_t(edge_index.back());
    // The unique records, packed: each bucket's start is its first edge's index (the
    // deduplicated array held six records a cell until the boundary relations were done).
    {
      std::vector<uint64_t> packed(E);
      for_each_bucket(nb, [&](int32_t b) {
        std::copy(edge_rec.begin() + edge_offset[b], edge_rec.begin() + edge_offset[b] + edge_count[b],
                  packed.begin() + edge_index[b]);
      });
      edge_rec.swap(packed);
      edge_offset = edge_index;
    }
    cx.edges.resize(E);
    cx.edge_shift.resize(E);
    cx.edge_in_alpha.resize(E);
    std::atomic<bool> hidden_endpoint{false};
    for_each_bucket(nb, [&](int32_t b) {
      const uint64_t* e = edge_rec.data() + edge_offset[b];
      for (int64_t k = 0; k < edge_count[b]; ++k) {
        const int64_t i = edge_index[b] + k;
        const int32_t r1 = int32_t(e[k] >> 9);
        cx.edges[i] = {vertex(b), vertex(r1)};
        if (cx.edges[i][0] < 0 || cx.edges[i][1] < 0) hidden_endpoint = true;
        cx.edge_shift[i] = {0, int8_t(int((e[k] >> 1) & 0xff) - 128)};
        cx.edge_in_alpha[i] = (e[k] & 1) && r1 < num_samples;
      }
    });
    if (hidden_endpoint) throw std::runtime_error("periodic triangulation: edge to a hidden vertex");
  }

  void release_cells() { std::vector<RawCell>().swap(cells); }
  void release_faces_and_records() {
    std::vector<FaceRecord>().swap(faces.records);
    std::vector<int64_t>().swap(faces.offset);
    std::vector<uint64_t>().swap(edge_rec);
    std::vector<int32_t>().swap(cell_to_tet);
  }

  void boundary_relations() {
    // Boundary relations: the edge opposite vertex k of a triangle joins its other two.
    const auto find_edge = [&](int32_t r0, int32_t r1, int shift) -> int32_t {
      const uint64_t* first = edge_rec.data() + edge_offset[r0];
      const uint64_t* last = first + edge_count[r0];
      const uint64_t key = edge_search_key(r1, shift);
      const uint64_t* it =
          std::lower_bound(first, last, key, [](uint64_t v, uint64_t k) { return (v >> 1) < k; });
      if (it == last || (*it >> 1) != key) return -1;
      return int32_t(edge_index[r0] + (it - first));
    };
    cx.triangle_edges.resize(cx.triangles.size());
    std::atomic<bool> missing{false};
    for_each_bucket(nb, [&](int32_t b) {
      const FaceRecord* f = faces.records.data() + faces.offset[b];
      for (int64_t k = 0; k < tri_count[b]; ++k) {
        const FaceRecord& p = f[2 * k];
        auto& te = cx.triangle_edges[tri_offset[b] + k];
        te = {find_edge(p.r1, p.r2, p.s2 - p.s1), find_edge(b, p.r2, p.s2), find_edge(b, p.r1, p.s1)};
        if (te[0] < 0 || te[1] < 0 || te[2] < 0) missing = true;
      }
    });
    if (missing) throw std::runtime_error("periodic triangulation: missing edge");
    for (const auto& tt : cx.tetrahedron_triangles)
      for (int32_t f : tt)
        if (f < 0) throw std::runtime_error("periodic triangulation: missing triangle");
  }
};

}  // namespace

void assemble_periodic_complex(std::vector<RawCell>&& cells, MatchedFaces&& faces,
                               const std::vector<int32_t>& rank_to_vertex, int32_t num_samples,
                               Complex& cx) {
  if (!faces.consistent) throw std::logic_error("assemble_periodic_complex: faces not matched");
  // The inputs are let go of step by step, so that the complex grows into their memory: the
  // cells once the tetrahedra and edges are out, the faces (and the edge records and the cell
  // map) once the triangles and the boundary relations are.
  Assembly a{cells, faces, rank_to_vertex, num_samples, cx};
  a.tetrahedra();  // the owned finite cells
  a.edges();
  a.release_cells();
  a.triangles();  // with their cofaces and the tetrahedra's triangles
  a.boundary_relations();
  a.release_faces_and_records();
}

}  // namespace ebcs
