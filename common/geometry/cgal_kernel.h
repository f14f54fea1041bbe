#pragma once
// The CGAL kernels of the project, named once. Included only by *_cgal.cpp files: no public
// header exposes CGAL types.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace ebcs::cgal {

// Epick: exact predicates on double coordinates, constructions in double. Every test that
// decides something (polygon overlap, the push corridor, convex decomposition, shape
// validation) and the regular triangulation of the lifted samples (its Weighted_point_3 and
// power tests; no separate traits class) use it: the inputs are doubles and only the
// predicates' signs must be right.
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

// Epeck: exact constructions too. Only the mesh reader's silhouette (Boolean set operations
// of projected faces) needs it, because it builds new intersection points and must then
// decide predicates on them exactly.
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;

}  // namespace ebcs::cgal
