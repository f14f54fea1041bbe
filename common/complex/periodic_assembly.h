#pragma once
// From the owned cells of a padded triangulation to the canonical periodic complex.
//
// Every simplex is filed under the rank of its lowest vertex (which the owned representative
// has unshifted), so sorting and deduplicating happen per rank bucket: small, independent sorts
// run in parallel, and the records are compact (a face 16 bytes, an edge 8), which matters as
// much as the sorting since first touching memory is a large part of the cost on this machine.
// Buckets in rank order, each sorted by the rest of the key, give exactly the canonical order
// of complex.h (sorted vertex tuples, then shifts), whatever the thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "common/complex/complex.h"
#include "common/complex/padded_triangulation.h"

namespace ebcs {

// A finite triangle of an owned cell, filed under its lowest rank r0.
struct FaceRecord {
  int32_t r1, r2;  // the other two ranks, ascending
  int32_t cell;    // index into the owned cells
  int8_t s1, s2;   // shifts of r1 and r2 relative to r0
  uint8_t local;   // the facet opposite this vertex of the cell (rank order)
  uint8_t in_alpha;
};

// The triangles of the owned cells, bucketed by lowest rank and sorted: the two-coface check,
// kept for the assembly when it passes.
struct MatchedFaces {
  std::vector<int64_t> offset;  // bucket r holds records [offset[r], offset[r + 1])
  std::vector<FaceRecord> records;
  bool consistent = false;
  std::string problem;  // when not consistent
};

// num_ranks: base points (samples and frame). Checks that every triangle has exactly two
// cofaces among the owned cells.
MatchedFaces match_faces(const std::vector<RawCell>& cells, int32_t num_ranks);

// Tetrahedra, triangles (with cofaces), edges and the boundary relations of the complex, in
// canonical order. rank_to_vertex maps a rank to its complex vertex (-1: hidden);
// ranks >= num_samples are frame points, whose simplices are never in A. Vertices must
// already be in cx. Takes the cells and faces over and lets go of them as it goes (they are
// the size of the complex).
void assemble_periodic_complex(std::vector<RawCell>&& cells, MatchedFaces&& faces,
                               const std::vector<int32_t>& rank_to_vertex, int32_t num_samples,
                               Complex& cx);

}  // namespace ebcs
