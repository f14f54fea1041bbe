#pragma once
// Adaptive refinement (docs/design.md, "Adaptive refinement"; issue 10): a uniform pass with
// part of the sample budget, then rounds that draw the rest near the escape passages (and, if
// asked, void bottoms) of every direction's best cages (common/cages/refinement_targets.h), rebuilding the
// complex in memory between rounds. The result is one sample set for all directions, which
// the driver then triangulates and sorts as usual, so every soundness argument of a uniform
// run applies to it unchanged. What the rounds did is in the result's `refinement`.
#include <cstdint>
#include <vector>

#include "common/cages/refinement_targets.h"
#include "common/geometry/shape_io.h"
#include "common/io/samples_file.h"
#include "common/sampling/refined_sampling.h"
#include "common/sampling/sampling.h"
#include "stages/persistence/persistence_stage.h"

namespace ebcs {

// Rounds when none are asked for (--refine not given): default_refine_rounds(samples); the
// uniform pass's share likewise (--refine-first-fraction not given).
constexpr int kAutoRefineRounds = -1;
constexpr double kAutoRefineFirstFraction = -1;
// The default, chosen by the worst seed (scripts/bench_refine_seeds.py; docs/design.md,
// "Adaptive refinement"): one first round, with 40% of the samples under 25,000 and 20% from
// there, near thin walls and (under kBoundaryShareBelow) toward the collision boundary (half of
// the rest from kHalfBoundaryFrom, all of it below). On the 8
// reference pairs at 12,500-50,000 samples, seeds 1-6, its worst seed stays close to uniform
// sampling's on every row and far above it where the uniform pass leaves the best cage open
// (obj1 in the jaw at 12,500: 0.97 against 0.56), where the three cage rounds of earlier
// versions lost up to 0.43 (0.554 against 0.987 at 25,000): a round that targets the cages it
// has spends its samples on a minor cage when the best one is not closed yet. A first round
// needs no analysis, so it costs about what the uniform samples it replaces cost.
constexpr int64_t kLargerFirstPassFrom = 25000, kHalfBoundaryFrom = 40000,
                  kBoundaryShareBelow = 150000;
int default_refine_rounds(int64_t samples);
double default_refine_first_fraction(int64_t samples);
struct RefineOptions;
// The first round's shares by --samples (the rest of RefineOptions as declared): half near
// thin walls (when the samples show one), the rest toward the boundary under
// kHalfBoundaryFrom, half of it from there, and uniform from kBoundaryShareBelow.
RefineOptions default_refine_options(int64_t samples);
constexpr double kDefaultRefineFirstFraction = 0.6;

struct RefineOptions {
  int rounds = 1;                                      // 0: the paper's uniform sampling
  // The first rounds draw toward thin walls and the collision boundary, with no analysis; the
  // later ones toward the passages of the cages they find.
  int boundary_rounds = 1;
  // Of a first round: the share near thin walls (thin_wall_targets with thin_factor; only
  // when the samples show one), then of the rest the share toward the boundary
  // (boundary_targets); the remainder is drawn uniformly.
  double thin_factor = kDefaultThinFactor;
  double thin_share = 0.5;
  double boundary_share_of_first = 1.0;
  double first_fraction = kDefaultRefineFirstFraction;  // of the samples, in the uniform pass
  double time_budget = 0;  // seconds for the rounds (0: none); a round that would start past
                           // it is skipped and its samples drawn uniformly instead
  // A round with no cage to refine draws this share of its samples toward the collision
  // boundary (common/sampling/refined_sampling.h, boundary_targets) and the rest uniformly.
  double boundary_share = 0.5;
  RefinementTargetOptions targets;
};

SampleSet refine_samples(const PartFrame& part, const PreparedShape& gripper,
                         const SamplingOptions& sampling, const std::vector<double>& angles,
                         double force, const PersistenceStageOptions& persistence,
                         const RefineOptions& options);

}  // namespace ebcs
