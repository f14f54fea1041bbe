#pragma once
// Persistence engines over one complex and one filtration (PHAT's split of algorithm and
// representation: the engine is chosen at run time, the complex and filtration are shared).
//
// H2 pairs of the decreasing filtration: a void is born when triangle `birth_triangle`
// enters (value `birth`) and dies when 3-cell `death_tetrahedron` enters (value `death`).
// The outside 3-cell enters last, at -inf, and is never a death.
#include <cstdint>
#include <memory>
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
};

class PersistenceEngine {
 public:
  virtual ~PersistenceEngine() = default;
  virtual const char* name() const = 0;
  virtual PersistenceResult compute(const Complex& complex, const Filtration& filtration) const = 0;
};

// "union-find" (default, fast, gives VoidStructure) or "phat" (twist reduction, pairs only).
std::unique_ptr<PersistenceEngine> make_persistence_engine(const std::string& name);
constexpr const char* kDefaultPersistenceEngine = "union-find";

}  // namespace ebcs
