#include "pipelines/synthesize/refine.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/cages/centroid_tests.h"
#include "common/cages/ranking.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "common/sampling/refined_sampling.h"
#include "common/util/progress.h"
#include "common/util/timer.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/triangulate/triangulate_stage.h"

namespace ebcs {

int default_refine_rounds(int64_t) { return 1; }

double default_refine_first_fraction(int64_t samples) {
  return samples < kLargerFirstPassFrom ? 0.6 : 0.8;
}

RefineOptions default_refine_options(int64_t samples) {
  RefineOptions o;  // the first fraction is resolved with the options (resolved_options)
  // From kBoundaryShareBelow the rest of the round is uniform: half the round near thin walls
  // keeps a 0.05-thick cup's cage at 400,000 (3.495 of 3.5; a quarter: 2.83), the whole round
  // cost obj6 in the Zymark 0.05 of the reference at 200,000 (worst of 6 seeds).
  // From kHalfBoundaryFrom half the rest goes toward the boundary and half is uniform: with
  // all of it toward the boundary the worst of six seeds lost 0.046 of the reference against
  // uniform sampling (obj2 in the Barrett at 50,000) and 0.055 (obj6 in the Zymark at
  // 100,000); with half, at most 0.005 at either count. Below it (25,000: obj7 in the Zymark
  // 0.934 with half against 0.948 with all) all of it.
  if (samples >= kBoundaryShareBelow)
    o.boundary_share_of_first = 0;
  else if (samples >= kHalfBoundaryFrom)
    o.boundary_share_of_first = 0.5;
  return o;
}

SampleSet refine_samples(const PartFrame& part, const PreparedShape& gripper,
                         const SamplingOptions& so, const std::vector<double>& angles, double force,
                         const PersistenceStageOptions& po, const RefineOptions& o) {
  Timer total;
  RefinementRecord rec;
  const int64_t n = so.samples;
  // One progress line for all of sampling: the uniform pass, then each round's samples.
  ProgressBar bar("sampling", n, so.quiet);
  SamplingOptions first = so;
  first.quiet = true;
  if (o.rounds > 0)
    first.samples = std::max<int64_t>(1, std::llround(double(n) * o.first_fraction));
  SampleSet s = sample_poses(part, gripper, first);
  s.params.samples = n;
  s.params.refine_rounds = o.rounds;
  s.params.refine_first_fraction = o.rounds > 0 ? o.first_fraction : 0;
  s.round.assign(s.size(), 0);
  rec.samples_per_round.push_back(int64_t(s.size()));
  rec.attempts_per_round.push_back(s.attempts);
  bar.update(int64_t(s.size()));
  CageOptions co;
  // Every cage is a target candidate, also those under u_t: at the uniform pass the best
  // final cage often still leaks low (its energy then rises once its passage is refined).
  co.min_energy = 0;
  co.push_reachability = po.push;
  for (int r = 1; r <= o.rounds; ++r) {
    const int64_t want = (n - int64_t(s.size())) / (o.rounds - r + 1);
    std::vector<RefinementTarget> targets;
    bool boundary = false;
    const bool boundary_round = r <= o.boundary_rounds;
    std::vector<RefinementTarget> thin;
    if (boundary_round) {
      // Toward thin walls and the collision boundary, with no analysis: where balls are
      // small the union leaves the gaps that keep voids open, whether or not a cage exists
      // yet (docs/design.md, "Adaptive refinement").
      thin = thin_wall_targets(part, gripper, s, o.thin_factor);
      if (o.boundary_share_of_first > 0) targets = boundary_targets(s);
    } else if (!(o.time_budget > 0 && total.seconds() > o.time_budget)) {
      // Past the time budget a round only draws uniformly (no complex is built).
      const ComplexFile complex = run_triangulate_stage(s, TriangulateStageOptions());
      auto checker = make_checker(complex.geometry);
      double best = -std::numeric_limits<double>::infinity();
      const WholeInCollision walls = complex_walls(complex);
      const FiniteCandidates candidates = finite_candidates(complex.complex, &walls);
      const CentroidTests centroids(complex.complex, *checker);  // shared by the directions
      CageOptions round_co = co;
      round_co.centroid_tests = &centroids;
      for (double angle : angles) {
        const Filtration f = make_filtration(complex.complex, angle, force,
                                             FiltrationValues::kCovered, &walls, &candidates);
        const PersistenceResult pr =
            union_find_persistence(complex.complex, f, PersistencePairs::kPositive);
        const DirectionCages d = extract_cages(complex.complex, f, pr, *checker, round_co);
        if (const Cage* b = best_cage(d)) best = std::max(best, b->escape_energy);
        const auto t = refinement_targets(complex.complex, f, pr, d, o.targets);
        targets.insert(targets.end(), t.begin(), t.end());
      }
      rec.best_energy_per_round.push_back(best);
      // No cage anywhere yet: densify toward the collision space's boundary instead.
      if (targets.empty()) {
        targets = boundary_targets(s);
        boundary = true;
      }
    }
    rec.targets_per_round.push_back(int64_t(targets.size() + thin.size()));
    const int64_t before_attempts = s.attempts;
    // Attempts near targets: enough for `want` kept at a modest acceptance; what they do not
    // place (targets in free space) is drawn uniformly, so every round adds `want`.
    // Boundary densification takes only part of the round: at small sample counts the rest,
    // drawn uniformly, is what first closes a void (obj1 in the jaw at 8,000 samples has no
    // cage with the whole round near the boundary, cages in every direction with half).
    // The first round: thin_share of it near thin walls (when there are any), then of the
    // rest boundary_share_of_first toward the boundary, and the remainder uniformly.
    const int64_t to_thin =
        thin.empty() ? 0 : int64_t(std::llround(o.thin_share * double(want)));
    sample_near_targets(part, gripper, thin, r, to_thin, 8 * to_thin, s);
    const double share = boundary_round ? o.boundary_share_of_first : boundary ? o.boundary_share : 1.0;
    const int64_t near = int64_t(std::llround(share * double(want - to_thin)));
    sample_near_targets(part, gripper, targets, r, near, 8 * near, s);
    sample_near_targets(part, gripper, {}, r, want - to_thin - near, 0, s);
    rec.samples_per_round.push_back(want);
    rec.attempts_per_round.push_back(s.attempts - before_attempts);
    bar.update(int64_t(s.size()));
  }
  bar.finish();
  s.timings["sampling"] = total.seconds();
  s.refinement = rec;
  return s;
}

}  // namespace ebcs
