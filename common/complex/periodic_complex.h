#pragma once
// Builds the periodic weighted alpha complex of a sample set (DESIGN.md, "theta is periodic").
//
// How periodicity is handled: the lifted samples X = (x, y, s*theta), theta in [0, 2 pi), are
// triangulated together with copies shifted by whole periods into a padding band of height
// `padding` on both sides of the base period. A cell is *owned* when its lowest-rank vertex
// is an unshifted point; each periodic cell has one owned representative, and identifying a
// simplex with its shifts gives the complex of R^2 x S^1. The result is accepted only if
// (1) every owned cell's orthosphere provably meets no point beyond the padding, so owned cells
// are exactly the cells of the periodic regular triangulation, and (2) every triangle has
// exactly two cofaces; otherwise the padding doubles (up to whole copies) and it retries.
//
// The outside: a frame of weight-0 points on a rectangle around the pose box (jittered so it
// is in general position, periodic like the samples). Every cell with a frame vertex, and
// every cell beyond the frame (CGAL's infinite cells), lies outside the pose box, where the
// part is free and can reach infinity without climbing; all of them are the one outside
// 3-cell. The stored complex holds the simplices made of sample vertices only.
#include <cstdint>
#include <map>
#include <string>

#include "common/complex/complex.h"
#include "common/geometry/shape.h"

namespace ebcs {

struct PeriodicComplexOptions {
  double initial_padding_fraction = 0.125;  // of the period
  double frame_margin_fraction = 0.05;      // of the pose box's larger side
  bool parallel = false;
};

struct PeriodicComplexReport {
  double padding = 0;           // the padding that succeeded
  int padding_attempts = 0;
  int64_t frame_points = 0;
  int64_t hidden_samples = 0;
  int64_t points_inserted = 0;  // the last attempt's base points plus copies
  // Euler characteristic of the whole periodic triangulation (samples and frame, a solid
  // torus: 0) and of the stored sample-only subcomplex.
  int64_t euler_whole = 0;
  int64_t euler_samples = 0;
  std::map<std::string, double> timings;
};

// Samples: lifted x, y, theta (radians, any value; wrapped to [0, 2 pi)), ball radius.
// box: the pose box that contains every colliding pose.
Complex build_periodic_complex(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& theta,
                               const std::vector<double>& radius, double theta_scale,
                               const BBox& box, const PeriodicComplexOptions& options,
                               PeriodicComplexReport* report = nullptr);

}  // namespace ebcs
