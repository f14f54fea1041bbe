#pragma once
// H2 persistence of one complex and one filtration. The union-find sweep computes the pairs and
// the void structure the cages need; PHAT's twist reduction computes the pairs only and is kept
// as the reference they are checked against (the tests, and --engine phat on every direction).
// They are not interchangeable engines: only union-find gives what extract_cages reads.
//
// H2 pairs of the decreasing filtration: a void is born when triangle `birth_triangle`
// enters (value `birth`) and dies when 3-cell `death_tetrahedron` enters (value `death`).
// The outside 3-cell enters last, at -inf, and is never a death.
#include <cstdint>
#include <string>
#include <vector>

#include "common/complex/complex.h"
#include "common/persistence/filtration.h"

namespace ebcs {

struct PersistencePair {
  int32_t birth_triangle = -1;
  int32_t death_tetrahedron = -1;
  double birth = 0;  // value of the birth triangle (+inf inside A)
  double death = 0;  // value of the death tetrahedron
  bool operator==(const PersistencePair& o) const {
    return birth_triangle == o.birth_triangle && death_tetrahedron == o.death_tetrahedron;
  }
};

// What the union-find sweep knows beyond the pairs (empty vectors from engines that do not).
struct VoidStructure {
  // For each pair (same order as pairs): the tetrahedra of the void at its birth level,
  // i.e. of the component that died; CSR layout.
  std::vector<int64_t> void_offsets;  // size pairs + 1
  std::vector<int32_t> void_tetrahedra;
  // For each tetrahedron: the value at which its complement component first joins the
  // outside (+inf if never: a complete cage).
  std::vector<double> escape_level;
  // The escape event itself, exactly (for telling cages apart without comparing energies).
  // escape_triangle[t]: the triangle whose entry joined t's component to the outside's, when
  // that happens at a finite level; -1 when escape_level[t] is +inf. Two tetrahedra with the
  // same escape triangle were in one component when it joined the outside.
  std::vector<int32_t> escape_triangle;
  // caged_component[t], for escape_level[t] = +inf: the oldest 3-cell (first to enter the
  // increasing sweep) of t's component of the free complement, the cells and triangles of
  // finite value, i.e. the component just before the +inf simplices (those in A) enter; for a
  // cell of A itself, t. -1 when t escapes at a finite level.
  std::vector<int32_t> caged_component;
};

struct PersistenceResult {
  std::vector<PersistencePair> pairs;  // sorted by birth_triangle
  VoidStructure voids;
  // Pairs of zero persistence (birth == death, +inf == +inf included) left out of `pairs`
  // and of the void structure (PersistencePairs::kPositive); 0 when all are kept.
  int64_t zero_persistence_pairs = 0;
};

// Which pairs union_find_persistence keeps: all (what PHAT's are compared with), or only those
// of positive persistence, the voids (birth > death, which is all extract_cages and the
// refinement read). Most pairs are of zero persistence (at 200k samples about three in four):
// keeping only the others spares their records and voids, tens of bytes a tetrahedron.
//
// kFiniteBirth: only the positive pairs born at a finite level, with escape_level,
// escape_triangle and caged_component as kPositive has them; zero_persistence_pairs counts the
// finite part's alone. The sweep stops where the +inf simplices start: the rest of it (about
// nine in ten triangles, those in A or wholly covered) only kills components at +inf, and
// records no finite escape (an escape at +inf is escape_level's default). What a ranking by
// finite escape energy reads (best_cages, escape carving's union-find): a void born at +inf
// holds only tetrahedra of +inf escape level, so it never ranks there.
enum class PersistencePairs { kAll, kPositive, kFiniteBirth };

// The pairs and the void structure, by the union-find sweep (engine_union_find.cpp).
PersistenceResult union_find_persistence(const Complex& complex, const Filtration& filtration,
                                         PersistencePairs keep = PersistencePairs::kAll);

// The pairs alone, by PHAT's twist reduction (engine_phat.cpp), sorted by birth_triangle: the
// reference cross-check of union_find_persistence.
std::vector<PersistencePair> phat_pairs(const Complex& complex, const Filtration& filtration);

// --engine: "union-find" (the default) computes persistence by union-find alone; "phat" also
// computes the pairs by PHAT and fails the run if they differ (a cross-check, slower). Parsed
// once where an option arrives; anything else is a UsageError naming the known names.
enum class PersistenceCheck { kNone, kPhat };
constexpr const char* kDefaultPersistenceEngine = "union-find";
PersistenceCheck parse_persistence_engine(const std::string& name);
inline std::vector<std::string> persistence_engine_names() { return {"union-find", "phat"}; }
// The name --engine, summary.json and the cages file parameters give it.
const char* persistence_engine_name(PersistenceCheck check);

}  // namespace ebcs
