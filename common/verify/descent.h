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

// The lowest pose reachable from q by checked motions that all stay below `ceiling`: a
// best-first search (lowest potential first) over a lattice of spacing `step` in the lifted
// space around q, for the floor of a basin that certified_descent cannot reach without
// climbing (a pocket of the free space beside a lower one, joined over a saddle). Why it keeps
// an escape energy a lower bound (docs/soundness.md, "Basin search"): every pose of the path is
// free and below the escape level L >= ceiling, so the path's end lies in q's component of
// the free poses below L, which never reaches the outside; its end needs L - P to escape.
struct BasinOptions {
  double step = 0;           // lattice spacing (lifted length, > 0)
  double ceiling = 0;        // every pose of the path lies below it (at most the escape level)
  int max_nodes = 2000;      // lattice nodes expanded
  // ... and the free radii's work (SeparationQuery::work, vertex pairs measured) the search
  // may spend, 0 for no limit: what bounds its cost on a part of many vertices.
  int64_t max_work = 0;
  double min_clearance = 0;  // free radius every pose of the path keeps (as DescentOptions)
};

// The poses of the path, q first, ending at the lowest node reached (only q when none is
// lower). Deterministic.
std::vector<Pose> lowest_reachable(const MotionChecker& motion, const Pose& q,
                                   const std::array<double, 2>& gradient,
                                   const BasinOptions& options);

}  // namespace ebcs
