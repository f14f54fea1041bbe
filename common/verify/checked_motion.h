#pragma once
// Checked motions (docs/soundness.md, "Upper bounds: checked escape paths"): a straight
// segment between two poses in the lifted space X = (x, y, s theta), theta taken the shorter
// way round the circle, counts as collision-free only when it is covered by free balls.
#include <cstdint>
#include <vector>

#include "common/geometry/shape.h"
#include "common/verify/separation.h"

namespace ebcs {

struct MotionOptions {
  // Step along the segment by this fraction of each ball's radius (< 1): every pose of the
  // segment lies strictly inside a free ball, at most `fraction` of its radius from the centre.
  double fraction = 0.9;
  // A ball smaller than this (lifted length) rejects the segment. A length: every caller sets
  // it relative to its scene (ebcs-verify: 1e-5 of the pose box; the descent: of the
  // complex's extent); the 1e-4 here only suits a unit-sized scene, such as the unit tests'.
  double min_step = 1e-4;
  // At most this many radius evaluations per segment (then it is rejected).
  int64_t max_evaluations = 100000;
};

// theta difference b - a wrapped to [-pi, pi]: the shorter way round.
double angle_difference(double a, double b);
// theta wrapped into [0, 2 pi).
double wrap_angle(double theta);
// The pose at fraction t in [0, 1] of the segment a -> b (theta the shorter way, in [0, 2 pi)).
Pose interpolate(const Pose& a, const Pose& b, double t);
// Lifted length |(dx, dy, s dtheta)| of the segment a -> b.
double lifted_distance(const Pose& a, const Pose& b, double theta_scale);

struct MotionStats {
  int64_t segments = 0, accepted = 0, evaluations = 0;
};

class MotionChecker {
 public:
  MotionChecker(const CollisionChecker& checker, double theta_scale, MotionOptions options = {});

  // The free-ball radius at q (SeparationQuery::free_radius), capped.
  double free_radius(const Pose& q, double cap) const { return query_.free_radius(q, cap); }

  // True only when the whole segment a -> b is proved collision-free. ra and rb, if >= 0,
  // are free radii already known at a and b (from free_radius; they save evaluations).
  // Not thread-safe for the statistics only (use one checker per thread for stats).
  bool segment_free(const Pose& a, const Pose& b, double ra = -1, double rb = -1) const;

  // Every segment of a path checked again.
  bool path_free(const std::vector<Pose>& path) const;

  const SeparationQuery& query() const { return query_; }
  const MotionOptions& options() const { return options_; }
  double theta_scale() const { return query_.theta_scale(); }
  MotionStats& stats() const { return stats_; }

 private:
  SeparationQuery query_;
  MotionOptions options_;
  mutable MotionStats stats_;
};

}  // namespace ebcs
