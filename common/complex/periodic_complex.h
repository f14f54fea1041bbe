#pragma once
// Builds the periodic weighted alpha complex of a sample set (docs/design.md, "theta is periodic").
//
// How periodicity is handled: the lifted samples X = (x, y, s*theta), theta in [0, 2 pi), are
// triangulated together with copies shifted by whole periods into a padding band of height
// `padding` on both sides of the base period. A cell is *owned* when its lowest-rank vertex
// is an unshifted point; each periodic cell has one owned representative, and identifying a
// simplex with its shifts gives the complex of R^2 x S^1. The result is accepted only if
// (1) no copy left out of the padding conflicts with an owned cell's orthosphere (checked
// against the actual left-out copies near it, omitted_copies.h), so owned cells
// are exactly the cells of the periodic regular triangulation, and (2) every triangle has
// exactly two cofaces; otherwise the padding grows (up to two whole periods), only the copies
// of the wider band are inserted into the same triangulation, and it retries. For speed the
// period is cut into slabs along z, each triangulated with its own padding band on its own
// thread; a cell is owned by the slab of its lowest-rank vertex, and the same check applies
// to each slab's left-out copies, so the owned cells are the same whatever the slab count.
//
// Why padded copies and not CGAL's Periodic_3_regular_triangulation_3 (docs/design.md, "Why not
// CGAL's Periodic_3_regular_triangulation_3"): that class is periodic in all three axes over
// one cube. It would glue the pose box's x and y edges (adding the 3-torus's spurious H2
// classes and leaving no unbounded outside to escape to), tie the x-y extent to the theta
// period 2 pi s, and cap every weight (below 1/64 of the squared side). Only theta is periodic
// here, so one axis is padded and the result checked.
//
// The outside: a frame of weight-0 points around the pose box (periodic like the samples).
// Frame points are free poses and ordinary vertices of the complex (sample index -1, never in
// A): the free space between the box and the frame gets its real potential values, so a free
// region inside the box is not declared escaped merely because a large Delaunay cell reaches
// from it to the frame. Only CGAL's infinite cells, beyond the frame's hull and so outside the
// box where the part is free and can reach infinity without climbing, are the outside 3-cell.
//
// Soundness needs a valid triangulation of the solid torus, with A inside the collision
// space; it does not need cells to be Delaunay. Cells with a sample vertex are checked to be
// exactly the periodic regular triangulation's (1); frame-only cells (slivers on the frame's
// hull have orthospheres too large to check) are covered by the two-coface check (2), and the
// Euler characteristic (0 for a solid torus) is recorded for the tests to verify.
#include <cstdint>
#include <map>
#include <string>

#include "common/complex/complex.h"
#include "common/geometry/shape.h"

namespace ebcs {

// PeriodicComplexOptions::slabs when not given: min(2, the run's worker threads).
constexpr int kAutoSlabs = 0;
constexpr int kMaxAutoSlabs = 2;

struct PeriodicComplexOptions {
  // Of the period. 0.12 suffices in one go for obj1..obj7 in the parallel jaw at 5k-200k
  // samples (0.08 fails for some); a failure costs an extension and a second extraction.
  double initial_padding_fraction = 0.12;
  double frame_margin_fraction = 0.05;  // of the pose box's larger side
  // Slabs of the period triangulated in parallel (padded_triangulation.h); the complex does
  // not depend on it. 0: one per worker thread of the run, at most two (kAutoSlabs). Each
  // slab adds two padding bands of copies: on one thread a second slab only costs (0.1 s of
  // the stage's 1.74 s at 200k samples, bench_pipeline (a)). At most two, as the count was
  // before it followed the threads: more slabs, and their bands, are not measured on more
  // than the 2 cores of the development machine.
  int slabs = kAutoSlabs;
  // Tests only: the first this many face matches count as failed, so that the path that
  // triangulates afresh with a wider padding (periodic_complex.cpp) is exercised.
  int failed_face_matches_for_tests = 0;
};

struct PeriodicComplexReport {
  double padding = 0;  // the padding that succeeded
  int padding_attempts = 0;
  int slabs = 0;  // the slabs the period was cut into (options.slabs, resolved)
  int64_t frame_points = 0;
  int64_t hidden_samples = 0;
  int64_t points_inserted = 0;  // the last attempt's base points plus copies
  // Euler characteristic of the whole periodic complex (samples and frame): 0, a solid torus.
  int64_t euler_whole = 0;
  std::map<std::string, double> timings;
};

// Samples: lifted x, y, theta (radians, any value; wrapped to [0, 2 pi)), ball radius.
// box: the pose box that contains every colliding pose.
Complex build_periodic_complex(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& theta, const std::vector<double>& radius,
                               double theta_scale, const BBox& box,
                               const PeriodicComplexOptions& options,
                               PeriodicComplexReport* report = nullptr);

}  // namespace ebcs
