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
#include "common/sampling/sampling.h"
#include "stages/persistence/persistence_stage.h"

namespace ebcs {

// Rounds when none are asked for (--refine not given): default_refine_rounds(samples).
constexpr int kAutoRefineRounds = -1;
// Fewer samples get more rounds: 3 under 75,000 samples, 2 under 150,000, else none (the
// uniform pass alone). A round costs one analysis (triangulation, filtration, persistence) of
// the samples drawn so far; with few samples the passages are coarse and the analyses cheap
// (docs/design.md, "Adaptive refinement": 8 reference pairs, 6 seeds, 50,000 samples: mean
// 0.93 of the reference with one round, 0.96 with three). From 150,000 on, with escape
// carving's ways in, a uniform run is as tight as a refined one of the same sample count
// with one round (8 pairs, 150k and 200k: within 0.005 on every pair), in 0.6-0.75x its time.
constexpr int64_t kThreeRoundsBelow = 75000, kTwoRoundsBelow = 150000;
int default_refine_rounds(int64_t samples);
constexpr double kDefaultRefineFirstFraction = 0.6;

struct RefineOptions {
  int rounds = 1;                                      // 0: the paper's uniform sampling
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
