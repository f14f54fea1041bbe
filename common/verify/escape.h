#pragma once
// The escape problem every planner of ebcs-verify solves, and what it returns. A path is a
// list of poses whose consecutive segments are checked motions; it ends outside the pose box
// (the sampling box holds every colliding pose, so from there the part reaches potential
// -infinity without climbing: docs/soundness.md). Its highest potential L is at a pose of the
// list (P is linear in x, y, so on a segment it is highest at an end), and L - P(start)
// is an upper bound on the start's escape energy.
#include <string>
#include <vector>

#include "common/geometry/shape.h"

namespace ebcs {

struct EscapeProblem {
  Pose start;
  BBox pose_box;                          // every colliding pose has (x, y) in it
  double angle_deg = 90;                  // uphill direction d
  double force = 1;                       // F
  double potential(const Pose& q) const;  // F d.(x, y)
  // Strictly outside the pose box: always free, and free to fall to -infinity.
  bool outside(const Pose& q) const {
    return q.x < pose_box.xmin || q.x > pose_box.xmax || q.y < pose_box.ymin || q.y > pose_box.ymax;
  }
};

struct EscapePath {
  bool found = false;
  std::vector<Pose> poses;   // start first, the last outside the pose box
  double max_potential = 0;  // L (valid when found)
  double seconds = 0;
  std::string planner;
  std::string detail;  // planner-specific notes (levels, nodes)
};

// L of a path: the largest potential of its poses.
double path_max_potential(const EscapeProblem& problem, const std::vector<Pose>& path);
// Lifted length sum_i |X_{i+1} - X_i|.
double path_length(const std::vector<Pose>& path, double theta_scale);

}  // namespace ebcs
