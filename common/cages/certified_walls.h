#pragma once
// Thin walls of the collision space, certified before any cage exists (issue 31;
// docs/soundness.md, "Certified walls"). Where the collision space is thin (a bar against a
// plate parallel to it, sheet metal), the samples' balls are smaller than their spacing and
// the union leaves gaps through the wall; every void then leaks. But the samples are poses in
// collision with known pair depths, and the simplex certificate
// (common/collision/simplex_certificate.h) shows a whole edge or triangle between them to lie
// in the collision space when one pair (part piece, gripper piece) overlaps at all its corners
// deeper than what the corners' theta spread can undo. Such a simplex holds no free pose, so
// the minimum of P over its free part is +inf: make_filtration gives it +inf, exactly as it
// gives a simplex its balls cover whole (cover_bounds.h, kFullyCovered), and lowers it to its
// faces as every value. Escape carving certifies pieces of simplices on the passages of the
// best cages; this certifies whole edges and triangles everywhere, from the pair depths at the
// vertices (one evaluation per sample vertex, for every direction), and then the pockets:
// tetrahedra outside A whose four triangles are in A or certified, which are then +inf too
// (no free path reaches them, so they were voids of their own born at +inf, two in three of
// the tetrahedra outside A; docs/design.md, "Pockets").
#include <cstdint>

#include "common/collision/certified_radius.h"
#include "common/collision/collision_checker.h"
#include "common/complex/complex.h"
#include "common/persistence/filtration.h"

namespace ebcs {

// The edges, triangles and pockets of `complex` not in A that the certificate puts wholly in
// the collision space, with `rule` the samples' radius rule (its theta scale and depth rounding
// eps). Frame vertices (no sample) have no depths and certify nothing. Deterministic for any
// thread count (each simplex's answer depends on its own vertices only).
WholeInCollision certify_walls(const Complex& complex, const CollisionChecker& checker,
                               const RadiusRule& rule);

}  // namespace ebcs
