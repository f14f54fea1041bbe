#pragma once
// Certified descent of a cage pose: from a free pose q, a path of checked motions
// (checked_motion.h) each of which ends strictly lower in P, so the whole path stays at or
// below P(q) (P is linear in (x, y) along a segment). Why it keeps an escape energy a lower
// bound (docs/soundness.md): if q's component of the free poses below the escape level L
// never reaches the outside, neither does the component of the path's end q', which is the
// same component; so q' needs at least L - P(q') > L - P(q) to escape.
#include <array>
#include <vector>

#include "common/geometry/shape.h"
#include "common/verify/checked_motion.h"

namespace ebcs {

struct DescentOptions {
  double first_step = 0;      // lifted length of the first try (> 0)
  double min_step = 0;        // give up on a direction set once the step is below this
  int max_segments = 400;     // segments tried (accepted or not) before stopping
  // Every pose of the path keeps at least this free radius (lifted), so that a planner
  // (ebcs-verify, whose balls stop at its own min_step) can still leave the last one.
  double min_clearance = 0;
};

// The poses of the path, q first; the last is the lowest reached. Deterministic.
std::vector<Pose> certified_descent(const MotionChecker& motion, const Pose& q,
                                    const std::array<double, 2>& gradient,
                                    const DescentOptions& options);

}  // namespace ebcs
