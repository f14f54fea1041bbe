#include "stages/filtration/filtration_stage.h"

#include <memory>
#include <stdexcept>

#include "common/cages/centroid_tests.h"
#include "common/collision/scene_checker.h"
#include "common/util/errors.h"
#include "common/util/progress.h"
#include "common/util/threads.h"
#include "common/util/timer.h"

namespace ebcs {

WholeInCollision complex_walls(const ComplexFile& c, const CollisionChecker* checker) {
  std::unique_ptr<CollisionChecker> own;
  if (!checker) {
    own = make_scene_checker(c.geometry, complex_depth_backend(c));
    checker = own.get();
  }
  return certify_walls(c.complex, *checker, complex_radius_rule(c));
}

FiltrationFile run_filtration_stage(const ComplexFile& c, const FiltrationStageOptions& o) {
  if (o.angles_deg.empty()) throw std::invalid_argument("at least one --direction is needed");
  if (!(o.force > 0)) throw std::invalid_argument("--force-bound must be positive");
  FiltrationFile out;
  out.complex_content_sha256 = complex_content_sha256(c);
  out.threads =
      int64_t(run_threads());
  if (o.carve_cages < 0) throw std::invalid_argument("--carve-cages must be >= 0");
  out.carve_cages = o.carve_cages;
  Timer t;
  const bool carve = o.carve_cages > 0;
  // One checker for the walls (unless given) and for carving: the caller's, or its own.
  std::unique_ptr<CollisionChecker> own_checker;
  const CollisionChecker* checker = o.checker;
  const RadiusRule rule = complex_radius_rule(c);
  if (!checker && (carve || !o.walls)) {
    own_checker = make_scene_checker(c.geometry, complex_depth_backend(c));
    checker = own_checker.get();
  }
  CarveOptions co;
  co.cages = o.carve_cages;
  // One complex's directions test the same centroids: shared (the caller's, or this stage's).
  std::unique_ptr<CentroidTests> own_centroids;
  co.centroid_tests = o.centroid_tests;
  if (carve && !co.centroid_tests) {
    own_centroids = std::make_unique<CentroidTests>(c.complex, *checker);
    co.centroid_tests = own_centroids.get();
  }
  WholeInCollision own;
  const WholeInCollision* walls = o.walls;
  if (!walls) {
    Timer tw;
    own = certify_walls(c.complex, *checker, rule);
    walls = &own;
    out.timings["walls"] = tw.seconds();
  }
  // The simplices each direction computes (the others are +inf in every direction).
  FiniteCandidates own_candidates;
  const FiniteCandidates* candidates = o.walls ? o.candidates : nullptr;
  if (!candidates) {
    own_candidates = finite_candidates(c.complex, walls);
    candidates = &own_candidates;
  }
  const size_t m = o.angles_deg.size();
  double carving = 0;
  for (size_t k = 0; k < m; ++k) {
    // One line per direction (a direction is one sort of every simplex: seconds to minutes).
    const std::string which = "direction " + std::to_string(k + 1) + "/" + std::to_string(m);
    ProgressStep step(o.quiet,
                      which + " (" + format_number(o.angles_deg[k]) + " deg): ordering " +
                          std::to_string(c.complex.num_vertices() + c.complex.num_edges() +
                                         c.complex.num_triangles() + c.complex.num_tetrahedra()) +
                          " simplices",
                      which);
    out.directions.push_back(make_filtration(c.complex, o.angles_deg[k], o.force,
                                             FiltrationValues::kCovered, walls, candidates));
    if (carve) {
      Timer tc;
      const CarveReport r = carve_escape_passages(c.complex, out.directions.back(), *checker, rule, co);
      out.carved.push_back(r);
      carving += tc.seconds();
    }
    step.done();
  }
  out.timings["filtration"] = t.seconds();
  if (carve) out.timings["carving"] = carving;
  return out;
}

}  // namespace ebcs
