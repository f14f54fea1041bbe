#include "stages/persistence/persistence_stage.h"

#include <cstdio>
#include <stdexcept>

#include "common/cages/centroid_tests.h"
#include "common/collision/collision_checker.h"
#include "common/persistence/force_mode.h"
#include "common/collision/scene_checker.h"
#include "common/geometry/shape_io.h"
#include "common/util/errors.h"
#include "common/util/progress.h"
#include "common/util/text.h"
#include "common/util/threads.h"
#include "common/util/timer.h"

namespace ebcs {

std::map<std::string, std::string> persistence_parameter_text(const PersistenceStageOptions& o) {
  return {{"engine", persistence_engine_name(o.engine)},
          {"min_energy", exact_text(o.min_energy)},
          {"mode", force_mode_name(o.push ? ForceMode::kPush : ForceMode::kGravity)}};
}

PersistenceStageOptions resolved_persistence_options(PersistenceStageOptions o, double rho,
                                                     double force) {
  o.min_energy = resolve_min_energy(o.min_energy, rho, force);
  return o;
}

std::unique_ptr<CollisionChecker> make_checker(const EmbeddedGeometry& g) {
  return make_scene_checker(g);
}

DirectionCages run_persistence_direction(const ComplexFile& c, const Filtration& f,
                                         const CollisionChecker& checker,
                                         const PersistenceStageOptions& o,
                                         std::map<std::string, double>* timings) {
  Timer t;
  const PersistenceCheck check = o.engine;
  // All pairs only for the comparison with PHAT's; the cages need the voids alone.
  PersistenceResult r = union_find_persistence(
      c.complex, f,
      check == PersistenceCheck::kPhat ? PersistencePairs::kAll : PersistencePairs::kPositive);
  double t_uf = t.seconds();
  if (check == PersistenceCheck::kPhat) {
    Timer tp;
    if (!(phat_pairs(c.complex, f) == r.pairs))
      throw std::logic_error("PHAT and union-find disagree on the H2 pairs");
    if (timings) (*timings)["persistence_phat"] += tp.seconds();
  }
  Timer tc;
  CageOptions co;
  co.min_energy = resolve_min_energy(o.min_energy, c.geometry.rho, f.force);
  co.push_reachability = o.push;
  co.centroid_tests = o.centroid_tests;
  DirectionCages d = extract_cages(c.complex, f, r, checker, co);
  if (timings) {
    (*timings)["persistence_union_find"] += t_uf;
    (*timings)["cages"] += tc.seconds();
  }
  return d;
}

CagesFile run_persistence_stage(const ComplexFile& c, const std::string& filtration_path,
                                const PersistenceStageOptions& given) {
  FiltrationFile header = read_filtration_header(filtration_path);
  // The directions of one filtration file share one force (filtration_content_sha256).
  const PersistenceStageOptions o = resolved_persistence_options(
      given, c.geometry.rho, header.directions.empty() ? 1.0 : header.directions[0].force);
  if (header.complex_content_sha256 != complex_content_sha256(c))
    throw InputError(filtration_path + ": was built from another complex (content hash " +
                     header.complex_content_sha256.substr(0, 12) + "..., the complex's is " +
                     complex_content_sha256(c).substr(0, 12) + "...)");
  auto checker = make_checker(c.geometry);
  CagesFile out;
  std::vector<double> angles;
  for (const auto& d : header.directions) angles.push_back(d.angle_deg);
  out.filtration_content_sha256 =
      filtration_content_sha256(header.complex_content_sha256, angles,
                                header.directions.empty() ? 1.0 : header.directions[0].force,
                                header.carve_cages);
  out.parameters = persistence_parameter_text(o);
  out.threads =
      int64_t(run_threads());
  // The directions share the centroids' tests (the caller's, if it has them).
  std::unique_ptr<CentroidTests> own_centroids;
  PersistenceStageOptions po = o;
  if (!po.centroid_tests) {
    own_centroids = std::make_unique<CentroidTests>(c.complex, *checker);
    po.centroid_tests = own_centroids.get();
  }
  for (size_t k = 0; k < header.directions.size(); ++k) {
    const std::string which =
        "direction " + std::to_string(k + 1) + "/" + std::to_string(header.directions.size());
    ProgressStep step(o.quiet,
                      which + " (" + format_number(header.directions[k].angle_deg) +
                          " deg): persistence and cages",
                      which);
    FiltrationFile one = read_filtration(filtration_path, int(k));
    const Filtration& f = one.directions[k];
    check_filtration_matches(filtration_path, k, f, c.complex);
    out.directions.push_back(run_persistence_direction(c, f, *checker, po, &out.timings));
    step.done();
  }
  return out;
}

}  // namespace ebcs
