#pragma once
// Where adaptive refinement draws its samples (docs/design.md, "Adaptive refinement"): the two
// places that decide a cage's bound. Its escape level is the value of the triangle at which
// its component first joins the outside; the other triangles on the boundary of that
// component with values just above it are the next passages once that one is closed. Its
// potential is that of the lowest free candidate pose of its void. Samples near the passages
// (where uniform balls leave gaps that collision-space poses would fill) raise the level;
// samples near the bottom let a lower free pose be found.
#include <array>
#include <cstdint>
#include <vector>

#include "common/cages/cages.h"
#include "common/complex/complex.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"

namespace ebcs {

// A place to refine: a lifted point (x, y, s theta; z may lie outside [0, period), samplers
// wrap it) and the half-width of the cube around it that attempts are drawn from.
struct RefinementTarget {
  std::array<double, 3> center{0, 0, 0};
  double half_width = 0;
};

// Defaults measured with scripts/bench-tightness.sh (docs/design.md, "Adaptive refinement"):
// many cages with a few passages each beat a few cages with many, because at the uniform pass
// the best final cage is often not yet the best one (its passage still leaks low). Bottoms
// get no samples by default: the certified descent (common/verify/descent.h) lowers the pose
// without them, and their share does more at the passages (8 reference pairs, 2 seeds, 200k:
// mean 0.944 -> 0.949 of the reference, lowest 0.885 -> 0.897).
struct RefinementTargetOptions {
  int cages = 32;             // best cages of the direction that get targets
  int passages = 24;          // boundary triangles per cage, lowest value first
  int bottoms = 0;            // lowest free void tetrahedra per cage
  double level_window = 1.0;  // passages up to level + window * escape energy
  double scale = 3.0;         // cube half-width = scale * the simplex's centroid-to-vertex radius
};

// Targets for the best cages of one direction, in a deterministic order (cage rank, then
// passages by value, then bottoms by value). Complete cages (escape level +inf) get bottom
// targets only.
std::vector<RefinementTarget> refinement_targets(const Complex& complex,
                                                 const Filtration& filtration,
                                                 const PersistenceResult& persistence,
                                                 const DirectionCages& cages,
                                                 const RefinementTargetOptions& options = {});

}  // namespace ebcs
