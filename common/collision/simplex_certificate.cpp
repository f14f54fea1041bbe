#include "common/collision/simplex_certificate.h"

#include <algorithm>
#include <cmath>

#include "common/geometry/shape_io.h"
#include "common/lift/lift.h"

namespace ebcs {

SimplexCertificate::SimplexCertificate(const CollisionChecker& checker, double theta_scale,
                                       double eps)
    : checker_(checker), theta_scale_(theta_scale), eps_(eps) {
  const std::vector<ConvexPiece>& pieces = checker.depth_part_pieces();
  lambda_origin_ = checker.rotation_lipschitz();
  for (const ConvexPiece& p : pieces) {
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (const Vec2& v : p.vertices) {
      xmin = std::min(xmin, v.x), xmax = std::max(xmax, v.x);
      ymin = std::min(ymin, v.y), ymax = std::max(ymax, v.y);
    }
    const Vec2 c{0.5 * (xmin + xmax), 0.5 * (ymin + ymax)};
    std::vector<Vec2> moved;
    moved.reserve(p.vertices.size());
    for (const Vec2& v : p.vertices) moved.push_back(v - c);
    lambda_centre_.push_back(support_rotation_lipschitz(moved));
    centre_norm_.push_back(std::hypot(c.x, c.y));
  }
  for (const ConvexPiece& g : checker.depth_gripper_pieces()) gripper_sides_.push_back(convex_sides(g.vertices));
  for (const ConvexPiece& p : pieces) part_sides_.push_back(convex_sides(p.vertices));
}

void SimplexCertificate::evaluate(const std::array<double, 3>& lifted, Depths& out) const {
  checker_.pair_depths(unlift(lifted, theta_scale_), out);
}

double SimplexCertificate::rotation_error(size_t i, double d) const {
  const double about_origin = lambda_origin_[i] * d / 2;
  const double about_centre = lambda_centre_[i] * d / 2 + centre_norm_[i] * (d * d / 8 + d * d * d / 6);
  return std::min(about_origin, about_centre);
}

bool SimplexCertificate::certifies(const std::array<double, 3>* corners,
                                   const Depths* const* depths, int n,
                                   double position_error) const {
  if (n <= 0) return false;
  double zmin = corners[0][2], zmax = corners[0][2];
  for (int k = 1; k < n; ++k) zmin = std::min(zmin, corners[k][2]), zmax = std::max(zmax, corners[k][2]);
  // The spread in theta, widened for the corners' own rounding.
  const double spread = (zmax - zmin + 2 * position_error) / theta_scale_ * (1 + 1e-9);
  if (!std::isfinite(spread)) return false;
  // Pairs are listed in ascending (part, gripper) order at every corner (pair_depths). One
  // pass finds the pairs present at every corner and tries the depths' claim on each; the
  // axes' claim, dearer, goes to those the depths leave, after every pair has had the first.
  thread_local std::vector<const CollisionChecker::PairDepth*> shallow;
  shallow.clear();
  for (const CollisionChecker::PairDepth& first : *depths[0]) {
    const size_t i = size_t(first.part);
    const double lambda = lambda_origin_[i];
    const double need = rotation_error(i, spread) * (1 + 1e-9) + eps_ +
                        position_error * (1 + lambda / theta_scale_);
    bool present = true, deep = first.depth > need;
    for (int k = 1; k < n && present; ++k) {
      const Depths& d = *depths[k];
      const auto it = std::lower_bound(
          d.begin(), d.end(), first, [](const CollisionChecker::PairDepth& a, const CollisionChecker::PairDepth& b) {
            return a.part != b.part ? a.part < b.part : a.gripper < b.gripper;
          });
      present = it != d.end() && it->part == first.part && it->gripper == first.gripper;
      deep = deep && present && it->depth > need;
    }
    if (deep) return true;
    if (present) shallow.push_back(&first);
  }
  for (const CollisionChecker::PairDepth* p : shallow)
    if (axes_overlap_throughout(size_t(p->part), size_t(p->gripper), corners, n, spread,
                                position_error))
      return true;
  return false;
}

}  // namespace ebcs
