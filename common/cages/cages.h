#pragma once
// From voids to cages (docs/design.md, "From voids to cages"; paper sec. IV-A).
//
// For each H2 pair with positive persistence, the void is the union-find component that died
// at the pair's birth level. Candidate poses are its tetrahedra's centroids, from the lowest
// potential up; the first that is collision-free by the exact test is the void's cage. Its
// escape energy is the level at which its component first joins the outside minus P(q): a
// lower bound, because the complement of the alpha complex contains the free space and
// every simplex's value is at most the potential of any pose in it. The paper's value (birth
// level minus P(q)) is kept beside it.
//
// One cage per escape event: the voids whose candidate poses lie in one component when that
// component joins the outside (the same triangle of the sweep; for complete cages, the same
// component of the free complement) are one way to cage the part, so only the best of them
// is ranked (the others get kSameEscape). Grouping only drops listed rows; no value changes.
//
// Then each listed cage's pose is moved lower by certified descent (CageOptions::descend):
// its escape level stays, its energy rises, and the list is ranked again.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "common/collision/collision_checker.h"
#include "common/complex/complex.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"

namespace ebcs {

class CentroidTests;  // common/cages/centroid_tests.h

// Why a pair did or did not become a cage.
enum class PairStatus : uint8_t {
  kCage = 0,             // a ranked cage
  kZeroPersistence = 1,  // birth == death: no void
  kNoFreeCandidate = 2,  // every candidate pose of the void is in collision
  kBelowMinEnergy = 3,   // escape energy below --min-energy
  kUnreachable = 4,      // pushing: the corridor from far ahead is blocked (kept, marked)
  kDuplicatePose = 5,    // a nested void whose cage pose is already another pair's cage
  kSameEscape = 6,       // its pose escapes in the same event as a better-ranked cage's: the
                         // same cage (the ranked one is the group's best)
};
constexpr uint8_t kMaxPairStatus = 6;
const char* pair_status_name(PairStatus s);

// Its fields are listed once, in common/cages/cage_fields.h: a new field goes there too (the
// cages file, summary.json, cages.csv and Python follow).
struct Cage {
  int32_t pair = -1;         // index into the direction's pairs
  int32_t tetrahedron = -1;  // of the void, where the pose was found (before the descent)
  // The escape event: the triangle at which the pose's component joins the outside (>= 0),
  // or for a complete cage (escape_level +inf) -1 - the oldest tetrahedron of its component
  // of the free complement (VoidStructure::caged_component). Equal events: the same cage.
  int64_t escape_event = 0;
  Pose pose;                 // theta in [0, 2 pi)
  double potential = 0;      // P(q)
  double escape_level = 0;   // first level joining the outside (+inf: complete cage)
  double escape_energy = 0;  // escape_level - P(q)
  double paper_energy = 0;   // birth - P(q)
  int64_t void_tetrahedra = 0;
  double void_volume = 0;  // lifted volume of the void's tetrahedra (units^2 * theta scale)
  bool reachable = true;   // pushing only; always true under gravity
};

struct DirectionCages {
  double angle_deg = kDefaultDirectionDeg;
  double force = kDefaultForceBound;
  // The H2 pairs with positive persistence (birth > death), sorted by birth triangle; the
  // zero-persistence pairs (no void) are only counted.
  std::vector<PersistencePair> pairs;
  std::vector<PairStatus> status;  // per pair (never kZeroPersistence)
  int64_t zero_persistence_pairs = 0;
  // Of the pairs pruned by u_t (kBelowMinEnergy): how many have a positive escape energy (weak
  // cages; the others' poses escape at no cost), and the highest escape energy among them all
  // (before the descent, which only listed cages get; -inf when none). What the hint of a run
  // that lists no cage tells: there are cages, only weaker than --min-energy.
  int64_t pruned_cages = 0;
  double best_pruned_energy = -std::numeric_limits<double>::infinity();
  // Cages ranked best first: reachable before unreachable, then escape energy (inf first),
  // then paper energy, then pair index. Unreachable ones appear only for pushing. One per
  // escape event: no two share an escape triangle or a caged component.
  std::vector<Cage> cages;
};

// The rank order of cages within a direction (DirectionCages::cages): reachable before
// unreachable, then the higher escape energy (inf first), then the higher paper energy, then
// the lower pair index. Also the rule that picks each escape event's listed cage.
bool cage_ranks_before(const Cage& a, const Cage& b);

// Moves the zero-persistence pairs (birth == death, +inf == +inf included) out of `pairs` and
// `status` into `zero_persistence_pairs`, renumbering Cage::pair. Idempotent.
void drop_zero_persistence_pairs(DirectionCages& d);

// The pruning threshold u_t: cages with a lower escape energy are not reported. An energy is a
// force times a length, so a fixed default would prune every cage of a part given in metres
// (obj1 x 0.01: its best cage, 0.08, is under the paper's 0.5) and none of one in microns.
// The default is relative to the scene: kRelativeMinEnergy * rho * F (rho: the part's radius
// about its rotation centre, F: the force bound), and 0.04 keeps the paper's 0.5 for its parts
// (rho 8.9-20.9; obj1: rho 12.2, 0.49). kDefaultMinEnergy marks "the relative default";
// an explicit --min-energy (>= 0) is absolute. Both are recorded as the value used.
constexpr double kDefaultMinEnergy = -1;
constexpr double kRelativeMinEnergy = 0.04;
inline double default_min_energy(double rho, double force) {
  return kRelativeMinEnergy * rho * force;
}
// `given` itself, or the relative default where it is kDefaultMinEnergy.
inline double resolve_min_energy(double given, double rho, double force) {
  return given == kDefaultMinEnergy ? default_min_energy(rho, force) : given;
}

// The --min-energy help of every executable that prunes.
constexpr const char* kMinEnergyHelp =
    "Prune cages below this escape energy u_t, an energy: force x length (default: relative to "
    "the scene, 0.04 rho F; rho the part's radius about its rotation centre, F --force-bound)";

struct CageOptions {
  // u_t. The library prunes nothing unless told: the stages resolve the scene's default
  // (resolve_min_energy) and pass it here.
  double min_energy = 0;
  bool push_reachability = false;         // check the straight corridor from far ahead (pushing)
  // Move each listed cage's pose down along a certified free path (common/verify/descent.h)
  // before the final ranking: a lower pose in the same component, a larger lower bound.
  bool descend = true;
  // ... and, for the cages that could still rank first, search the lowest pose reachable below
  // the escape level over a saddle (lowest_reachable, common/verify/descent.h): the floor of a
  // basin beside the descent's pocket.
  bool basin_search = true;
  // The tests of the tetrahedra's centroid poses, shared by the calls on one complex
  // (common/cages/centroid_tests.h; its checker answers them); null: each call tests its own.
  // The same answers either way.
  const CentroidTests* centroid_tests = nullptr;
};

// The pose at the centroid of a tetrahedron of the periodic complex.
Pose tetrahedron_centroid_pose(const Complex& complex, int32_t tetrahedron);
double tetrahedron_volume(const Complex& complex, int32_t tetrahedron);

DirectionCages extract_cages(const Complex& complex, const Filtration& filtration,
                             const PersistenceResult& persistence, const CollisionChecker& checker,
                             const CageOptions& options);

// The first `count` cages of extract_cages(...).cages (before any descent) that have a finite
// escape level and an escape energy above `above`, in that order (fewer if there are fewer):
// what escape carving starts from, without finding every void's pose. A void's escape energy
// is at most its highest escape level less the lowest vertex potential of its tetrahedra
// outside A (a free pose of a tetrahedron lies above its lowest vertex), so voids are taken in
// decreasing order of that bound, in growing batches, until none left can rank before the
// count-th (or qualify at all). Ranks by energy: options.push_reachability must be off. Their
// void_volume is left 0 (extract_cages computes it for the listed cages only). The voids born
// at +inf are never read (their tetrahedra escape at no finite level), so `persistence` may be
// of PersistencePairs::kFiniteBirth.
std::vector<Cage> best_cages(const Complex& complex, const Filtration& filtration,
                             const PersistenceResult& persistence, const CollisionChecker& checker,
                             const CageOptions& options, size_t count, double above);

}  // namespace ebcs
