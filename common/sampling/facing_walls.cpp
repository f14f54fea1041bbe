// Thin walls of the collision space found from the geometry alone (issue 31): where a thin
// part piece lies parallel to a thin gripper piece, face to face, the collision space is a wall
// as thin as their two widths along the common normal, and only in a band of theta a few of
// those widths over the part's length wide. A uniform pass puts a handful of samples there
// (the 0.01-thick cup at 1,000,000: no void closes), and the targets from thin samples cover
// only where those few landed; these targets tile the wall's waist itself.
#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "common/lift/lift.h"
#include "common/sampling/refined_sampling.h"

namespace ebcs {

std::vector<RefinementTarget> facing_wall_targets(const CollisionChecker& checker,
                                                  double theta_scale, double thin, double limit,
                                                  size_t max_targets) {
  std::vector<RefinementTarget> out;
  if (!(thin > 0) || !(limit >= thin) || !(theta_scale > 0)) return out;
  const auto& part = checker.depth_part_pieces();
  const auto& grip = checker.depth_gripper_pieces();
  // One wall per (part piece, gripper piece, theta): opposite faces of the two pieces give the
  // same translations.
  std::set<std::tuple<size_t, size_t, long long>> seen;
  for (size_t i = 0; i < part.size(); ++i) {
    const std::vector<ConvexSide> ps = convex_sides(part[i].vertices);
    for (size_t j = 0; j < grip.size(); ++j) {
      const std::vector<Vec2>& g = grip[j].vertices;
      for (const ConvexSide& gs : convex_sides(g)) {
        const double wg = gs.hi - gs.lo;
        if (!(wg < thin)) continue;  // the gripper piece is thick across this face
        for (const ConvexSide& p : ps) {
          // theta that turns the part face's normal to -n: the faces parallel, facing.
          double th = std::atan2(-gs.n.y, -gs.n.x) - std::atan2(p.n.y, p.n.x);
          th = wrap_theta(th);
          if (!seen.insert({i, j, std::llround(th * 1e9)}).second) continue;
          const double c = std::cos(th), s = std::sin(th);
          std::vector<Vec2> turned;
          for (const Vec2& v : part[i].vertices)
            turned.push_back({c * v.x - s * v.y, s * v.x + c * v.y});
          const Vec2 tau{-gs.n.y, gs.n.x};
          const auto [pn_lo, pn_hi] = projection(turned, gs.n);
          const double thick = (pn_hi - pn_lo) + wg;  // the wall's thickness at the waist
          if (!(thick < thin)) continue;
          const auto [pt_lo, pt_hi] = projection(turned, tau);
          const auto [gt_lo, gt_hi] = projection(g, tau);
          // Translations t = e n + u tau that overlap the pieces along n (e centred in the
          // interval where they do) and along tau (u over all of it).
          const double e = 0.5 * ((gs.lo - pn_hi) + (gs.hi - pn_lo));
          const double u0 = gt_lo - pt_hi, u1 = gt_hi - pt_lo;
          const int cols = int(std::clamp(std::ceil((u1 - u0) / thick), 1.0, double(max_targets)));
          // One row, at theta parallel: its cubes reach thick / s either way in theta, and
          // more rows (2 x thick apart while the wall stays under `limit`) thinned the waist
          // itself: the 0.02 cup at 200,000 and 250,000 samples (seed 1) 0.844 and 0.281 of
          // its truth with them against 1.0 and 0.999 without, the 0.01 cup at 600,000 none
          // against 0.999.
          for (int k = 0; k < cols; ++k) {
            const double u = u0 + (u1 - u0) * (k + 0.5) / cols;
            const Pose q{e * gs.n.x + u * tau.x, e * gs.n.y + u * tau.y, th};
            // Only where this is the wall: in collision, and no pair deeper than a thin
            // wall's half (inside a thick region the uniform samples do).
            const double d = checker.penetration_depth(q);
            if (!(d > 0 && d <= 0.5 * limit)) continue;
            out.push_back({lift(q, theta_scale), thick});
            if (out.size() >= max_targets) return out;
          }
        }
      }
    }
  }
  return out;
}

}  // namespace ebcs
