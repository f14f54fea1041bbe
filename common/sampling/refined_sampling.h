#pragma once
// Refinement sampling (docs/design.md, "Adaptive refinement"): colliding poses drawn near given
// places of the lifted space instead of uniformly in the pose box. Where a sample comes from
// never matters for soundness: each kept pose gets the same sound radius as a uniform one
// (CollisionChecker::depth_and_clearance, or the "rho" rule), so the union of balls still lies
// in the collision space. Deterministic for any thread count: every attempt has its own index
// (the set's attempt counter continues across rounds) and is a pure function of the seed, that
// index and the targets.
#include <cstdint>
#include <vector>

#include "common/cages/refinement_targets.h"
#include "common/collision/collision_checker.h"
#include "common/sampling/sampling.h"

namespace ebcs {

// Appends to `samples` `count` colliding poses of refinement round `round` (>= 1): the first
// up to `target_attempts` attempts go near `targets` (attempt k of the round to target k mod T,
// uniform in its cube, theta wrapped; poses outside the pose box are dropped), the rest
// uniformly in the pose box, as the uniform pass draws them, until `count` are kept. The
// radius rule and parameters are those recorded in samples.params; samples.attempts counts on
// and samples.round records the round. Throws InputError when no colliding pose turns up.
void sample_near_targets(const PartFrame& part, const PreparedShape& gripper,
                         const std::vector<RefinementTarget>& targets, int round, int64_t count,
                         int64_t target_attempts, SampleSet& samples);

// Targets toward the boundary of the collision space, for a round that has no cage to refine
// (thin walls and thin parts, where the uniform pass leaves every void leaking): a cube of
// half-width `scale` x radius around each sample, so that the new samples crowd where balls
// are small (their density around sample i goes as 1 / r_i^3), i.e. near the boundary.
std::vector<RefinementTarget> boundary_targets(const SampleSet& samples, double scale = 3.0);

// Targets in thin walls of the collision space (issue 31), from the geometry: a sample whose
// wall_thickness (CollisionChecker: how thick the collision space is across, at its pose) is
// under `factor` x the samples' spacing h = (V / n)^(1/3) (V the collision space's lifted
// volume, estimated from the acceptance rate) lies in a wall the balls cannot close, so it
// gets a cube of half-width its thickness; when any does, the waists of the walls thinner
// than kFacingThinSpacings x h that pieces make face to face follow (facing_wall_targets).
// Scale-free (h and the thicknesses are lengths of the scene); deterministic (one answer per
// sample, in sample order, then the faces in piece order). Empty when no sample is in a thin
// wall, e.g. on every reference pair from about 100,000 samples but two.
// 2, measured: the thin scenes close with 2 as with 3 (the 0.05 cup at 400,000: 526 thin
// samples, 3.495; the stick cup at 50,000: 3.498; with 1.5 the 0.05 cup closes no void), and
// on the reference pairs under 150,000 samples the worst seed stays within 0.015 of uniform
// sampling's (3 marked more of their samples and cost up to 0.057).
constexpr double kDefaultThinFactor = 2.0;

// Targets tiling the thin walls that the geometry itself makes (common/sampling/
// facing_walls.cpp): for each part piece turned face to face with a gripper piece, where the
// two widths across the faces sum to under `thin`, cubes of half-width that sum along the
// waist of the wall (at theta parallel, over the translations where the pieces overlap,
// centred across, spaced by it along the faces); only those in collision and no deeper than
// limit / 2. Deterministic; at most max_targets.
std::vector<RefinementTarget> facing_wall_targets(const CollisionChecker& checker,
                                                  double theta_scale, double thin, double limit,
                                                  size_t max_targets = 200000);
// `thin` for them, in samples' spacings: 0.6, measured. The faces of the 0.02- and 0.01-thick
// cups are 0.26 and 0.18 of 2 spacings at 400,000 and 1,000,000 samples (they close with
// these targets, not without); the reference pairs' facing pieces are at least 0.42 of it at
// 12,500 and 50,000 samples, and tiling them cost obj6 in the Zymark 0.06 of its reference at
// 12,500 (worst of six seeds) and obj4 in the Barrett 0.04 at 50,000.
constexpr double kFacingThinSpacings = 0.6;
std::vector<RefinementTarget> thin_wall_targets(const PartFrame& part, const PreparedShape& gripper,
                                                const SampleSet& samples,
                                                double factor = kDefaultThinFactor);

}  // namespace ebcs
