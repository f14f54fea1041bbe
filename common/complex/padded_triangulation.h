#pragma once
// The CGAL side of the periodic triangulation (the only CGAL translation unit of complex/):
// the regular triangulation of the base points plus their copies shifted by whole periods
// into the padding [-padding, period + padding), and the weighted alpha shape at alpha = 0.
// Reports the cells *owned* by the base period: those whose lowest-rank vertex is an
// unshifted base point. Each periodic cell has exactly one owned representative. The period
// may be cut into slabs triangulated separately (see `slabs`).
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace ebcs {

constexpr int32_t kInfiniteRank = INT32_MAX;  // CGAL's infinite vertex in a RawCell

struct PaddedTriangulationInput {
  // Base points in canonical rank order, z in [0, period).
  std::vector<std::array<double, 3>> position;
  std::vector<double> weight;  // squared ball radius (0 for frame points)
  double period = 0;
  double padding = 0;
  // Ranks >= num_samples are frame points. Cells made of frame points only lie beyond the
  // samples' hull and cannot touch a sample simplex, so the padding check skips them.
  int32_t num_samples = 0;
  // The base period is cut into this many slabs along z, each triangulated on its own (with
  // its own padding) in parallel; a cell belongs to the slab holding its lowest-rank vertex.
  // The owned cells, and so the complex, do not depend on it; only the work does (each slab
  // adds two padding bands). Slabs are the parallelism: CGAL's Parallel_tag insertion measured
  // no faster than sequential insertion here (2 cores) and needs libtbbmalloc.
  int slabs = 2;
  // Classify with CGAL::Fixed_alpha_shape_3 over the whole padded triangulation (the slow
  // reference) instead of the direct classification of the owned simplices only. Both use
  // the same exact predicates and give identical flags (tests/unit/complex/test_alpha_classification).
  bool reference_alpha_shape = false;
};

struct RawCell {
  std::array<int32_t, 4> rank;  // ascending; kInfiniteRank last for an infinite cell
  std::array<int8_t, 4> shift;  // period shift of each vertex (the first is 0: owned)
  uint8_t cell_in_alpha = 0;
  uint8_t facet_in_alpha = 0;  // bit j: the facet opposite vertex j (in `rank` order)
  uint8_t edge_in_alpha = 0;   // bits for vertex pairs 01,02,03,12,13,23
};

struct PaddedTriangulation {
  std::vector<RawCell> cells;                // owned cells, finite and infinite
  std::vector<uint8_t> base_vertex_present;  // 0: hidden by other weighted points
  std::vector<uint8_t> base_vertex_in_alpha;  // 0 for frame points (ranks >= num_samples)
  // Every owned finite cell's orthosphere provably meets no point beyond the padding: the
  // owned cells are then exactly those of the periodic regular triangulation.
  bool padding_sufficient = true;
  int64_t cells_failing_padding = 0;
  int64_t points_inserted = 0;  // base points plus copies
  int64_t finite_cells_total = 0;
  bool degenerate = false;  // an owned simplex uses two copies of one point (period too short)
  // When padding_sufficient is false: how far beyond the base period the conflicting copies
  // lay (an estimate for the next attempt's padding).
  double padding_needed = 0;
  // alpha_seconds: Fixed_alpha_shape_3 (reference only; the direct classification is part of
  // the extraction).
  double insert_seconds = 0, alpha_seconds = 0, extract_seconds = 0;
  double vertex_seconds = 0;  // the part of extract_seconds spent on the base vertices
};

// The CGAL triangulation, kept between attempts: when the padding turns out too thin, only
// the copies of the wider band are inserted (the regular triangulation of a point set does not
// depend on insertion order, so this equals inserting everything afresh).
class PaddedTriangulator {
 public:
  // Inserts input.padding. Reads the points of `input` where they are: it must outlive the
  // triangulator.
  explicit PaddedTriangulator(const PaddedTriangulationInput& input);
  ~PaddedTriangulator();
  PaddedTriangulator(const PaddedTriangulator&) = delete;
  PaddedTriangulator& operator=(const PaddedTriangulator&) = delete;

  // Inserts the copies in [-padding, -current) and [period + current, period + padding).
  void extend_padding(double padding);
  // Owned cells with their in-A flags, and the padding checks.
  PaddedTriangulation extract();
  double padding() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// PaddedTriangulator(input).extract().
PaddedTriangulation triangulate_padded(const PaddedTriangulationInput& input);

// Process-wide switch to the reference classification (as if every input had
// reference_alpha_shape set), for tests and benchmarks that reach triangulate_padded through
// build_periodic_complex. Returns the previous value.
bool set_reference_alpha_shape(bool on);

// The bare CGAL regular triangulation of the points (no copies, no alpha shape), for the
// benchmark's baseline; returns the number of finite cells.
int64_t bare_regular_triangulation(const std::vector<std::array<double, 3>>& position,
                                   const std::vector<double>& weight);

}  // namespace ebcs
