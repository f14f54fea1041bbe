#pragma once
// The steps a synthesis run shares with a multi-cell run (cells.h): its inputs, and the
// options it hands to the stage functions. One owner, so that a cell computes exactly what a
// run of its options computes.
#include <tbb/collaborative_call_once.h>

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "pipelines/synthesize/synthesize.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"

namespace ebcs {

struct Inputs {
  PartFrame part;
  PreparedShape gripper;
};

// Both shapes, read and validated (InputError naming the file).
Inputs read_inputs(const SynthesizeOptions& o);

// `o` with the defaults that are relative to the scene resolved (u_t: default_min_energy of
// the part's rho and --force-bound), and each such rule named in o.relative_defaults.
void resolve_scene_defaults(SynthesizeOptions& o, const Inputs& in);

// The sampling stage's options of a run.
SampleStageOptions sample_options(const SynthesizeOptions& o);

// The persistence stage's options of a run (refinement's rounds use them too).
PersistenceStageOptions persistence_options(const SynthesizeOptions& o);

// Warnings that help before the run (a part that cannot fit in the gripper at all), added to
// res.warnings.
void check_sizes(const SynthesizeOptions& o, const Inputs& in, SynthesizeResult& res);

// What a run's samples record of its input files (their sha256), set on `samples`.
void record_input_files(const SynthesizeOptions& o, SampleSet& samples);

// The warning of a run that kept fewer samples than asked for, if it did.
std::optional<std::string> kept_fewer_warning(const SynthesizeOptions& o, const SampleSet& samples);

// The collision checkers a complex's directions share, each prepared once (preparing a part
// decomposes it: 23 ms for one of 8,000 vertices, and each direction made its own for
// carving): cages() with the default depth backend (make_checker: the cages' collision
// tests, corridors and descents), carving() with the complex's own (the walls' and carving's
// certified balls, by the rule of its samples' radii). The same object when the two backends
// are the same (the default).
class SceneCheckers {
 public:
  explicit SceneCheckers(const ComplexFile& complex);
  const CollisionChecker& cages() const { return *cages_; }
  const CollisionChecker& carving() const { return carving_ ? *carving_ : *cages_; }

 private:
  std::unique_ptr<CollisionChecker> cages_, carving_;
};

// One direction's filtration, as a run with options `o` computes it; `walls`: the complex's
// certified walls (complex_walls), computed once for all directions (null: computed here);
// `checker`: SceneCheckers::carving() (null: made here).
// `candidates`: finite_candidates(complex, walls), with them (null: made here).
FiltrationFile direction_filtration(const ComplexFile& complex, const SynthesizeOptions& o,
                                    double angle_deg, const WholeInCollision* walls = nullptr,
                                    const CentroidTests* centroids = nullptr,
                                    const CollisionChecker* checker = nullptr,
                                    const FiniteCandidates* candidates = nullptr);

// The complex's certified walls and its finite candidates, computed on the first call only
// (thread-safe): the directions that need a filtration share them. `checker`:
// SceneCheckers::carving() (null: made on that call). A direction that calls while another computes them helps with that
// work (tbb::collaborative_call_once): with std::call_once it waited, blocked, and on two
// threads the walls of a run of several directions took one thread.
class SharedWalls {
 public:
  explicit SharedWalls(const ComplexFile& complex, const CollisionChecker* checker = nullptr)
      : complex_(complex), checker_(checker) {}
  const WholeInCollision* get();
  // The finite candidates of the complex with those walls (finite_candidates), made with them.
  const FiniteCandidates* candidates() {
    get();
    return &candidates_;
  }

 private:
  const ComplexFile& complex_;
  const CollisionChecker* checker_;
  tbb::collaborative_once_flag once_;
  WholeInCollision walls_;
  FiniteCandidates candidates_;
};

// One direction's cages file from its filtration (`filtration_hash`: the filtration's content
// hash, which the cages record as their provenance).
CagesFile direction_cages(const ComplexFile& complex, const Filtration& filtration,
                          const CollisionChecker& checker, const PersistenceStageOptions& po,
                          const std::string& filtration_hash);

// Adds "filtration" and "persistence" to `timings`: the directions' summed stage times, shared
// in proportion when they exceed the directions' wall time (the directions run in parallel).
void add_direction_timings(std::map<std::string, double>& timings, std::optional<double> f,
                           std::optional<double> p, double directions_wall);

// Adds "other" (the run's wall time `total` less its stage times) and "total" to `timings`.
void add_total_timings(std::map<std::string, double>& timings, double total);

}  // namespace ebcs
