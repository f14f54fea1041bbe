#pragma once
// Escape carving (docs/design.md, "Escape carving"; docs/soundness.md): raise the values of
// the edges and triangles a cage escapes through, with balls certified on demand where the
// samples' balls leave a gap.
//
// An edge's or triangle's value (kCovered) is a lower bound of the potential over the simplex
// minus the balls of nearby samples; at an escape passage it is decided by one spot that no
// ball covers (CoverPoint). If the pose there is in collision, its certified ball (the rule
// every sample's ball follows, common/collision/certified_radius.h) is subtracted too, and the
// bound is taken again: a higher lower bound of the same quantity, sound for the same reason
// as the samples' balls are. If the pose there is free, the value is already that of a free
// pose of the simplex, and the simplex is left as it is.
//
// Which simplices: those a cage's component could leave through. From each of the best cages
// of the filtration (union-find, one cage per escape event, energy > 0) a bottleneck search
// walks the dual graph (tetrahedra joined by triangles) in increasing triangle value, from the
// cage's tetrahedron. Before it crosses a triangle at or above the cage's escape level, the
// triangle (and any of its edges that decide its value) is carved; if its value rose, it
// goes back into the queue. The search ends when it crosses into the outside cell, or into a
// tetrahedron that joined the outside below the cage's escape level and whose ways out below
// it carving cannot cut (the shortest, breadth first, is carved triangle by triangle; one
// lifted to the level cuts it, and the next is tried: walls of Z the balls leave open are
// crossed there, below the level), or when its work limits are reached. A region without a
// way out below the level is closed, and the search goes on through it. Where the search
// ends, the ways in (from the tetrahedron this side of the last crossing back to the cage,
// below the level at which the search reached it) are cut the same way: walls inside the
// cage's component glue it to free space that truly leads out. If all are cut, the search
// starts again from the cage.
//
// Thin walls: the bounds also drop the parts of a simplex that the simplex certificate
// (common/collision/simplex_certificate.h) shows to lie wholly in the collision space, from
// the pair depths at their corners.
//
// Values only rise, and only to certified bounds, so every escape level stays a lower bound;
// faces stay at or above their cofaces (a raised triangle is the min of its carved bound and
// its edges', and a tetrahedron is untouched). The search is sequential and every step
// depends only on the complex, the filtration and the checker, so the result does not depend
// on the number of threads. `order` is rebuilt at the end.
#include <cstdint>

#include "common/collision/certified_radius.h"
#include "common/collision/collision_checker.h"
#include "common/complex/complex.h"
#include "common/persistence/cover_bounds.h"
#include "common/persistence/filtration.h"

namespace ebcs {

class CentroidTests;  // common/cages/centroid_tests.h

// Cages per direction whose escape passages are carved by default (0: none).
constexpr int kDefaultCarveCages = 3;

struct CarveOptions {
  int cages = kDefaultCarveCages;  // the best cages (by escape energy, one per escape event)
  int balls_per_carve = 8;         // certified balls added to a simplex in one carve
  int carves_per_simplex = 8;      // carves of one simplex (each after its value rose)
  // Work limit of one cage's search. The walls of a thin cup (plates 1/300 of its width,
  // scenes/thin-cup-0.02) take about 50,000 before the cage closes; 20,000 left it at 0.28
  // of its truth at 400k samples.
  int64_t carves_per_cage = 100000;
  int64_t tetrahedra_per_cage = 300000;   // tetrahedra one search may visit
  int ways_per_region = 64;  // ways out cut from one region that joined the outside below
  // Ways in: where the search ends, the ways from the cage to the crossing below its level
  // are cut (up to this many each time), and the search starts again (up to this many times).
  // A refined complex, dense near the passages, can need more than a hundred ways before the
  // first restart (obj7 in the Zymark at 50k: 129-192; 64 left it at 0.917 of the reference,
  // 1024 gives 0.951); the cost stays bounded by way_tetrahedra_per_cage.
  int ways_in_per_restart = 1024;
  int restarts_per_cage = 16;
  int64_t way_tetrahedra_per_cage = 3000000;  // tetrahedra all of one cage's way searches visit
  TriangleCoverBudget budget{9, 6000};    // finer than make_filtration's: few simplices
  // Also drop the pieces of a simplex that the simplex certificate puts wholly in the
  // collision space (common/collision/simplex_certificate.h): thin walls of Z.
  bool certify = true;
  // The complex's shared centroid tests (common/cages/centroid_tests.h) for the search of the
  // best cages; null: its own.
  const CentroidTests* centroid_tests = nullptr;
};

struct CarveReport {
  int64_t cages = 0;        // cages whose passages were searched
  int64_t simplices = 0;    // edges and triangles whose value rose
  int64_t balls = 0;        // certified balls added
  int64_t evaluations = 0;  // poses whose depth was computed for a ball
  int64_t certificate_evaluations = 0;  // poses whose pair depths the certificate computed
  // Not in files: tetrahedra the searches for ways (out and in) visited, and searches started
  // again after their ways in were cut.
  int64_t way_tetrahedra = 0;
  int64_t restarts = 0;
};

// Carves `filtration` (values raised, order rebuilt) for the complex it was made from, with
// kCovered values (make_filtration's default). `checker` is the scene's (as sampled: the
// embedded part and gripper), `rule` the samples' radius rule.
CarveReport carve_escape_passages(const Complex& complex, Filtration& filtration,
                                  const CollisionChecker& checker, const RadiusRule& rule,
                                  const CarveOptions& options = {});

}  // namespace ebcs
