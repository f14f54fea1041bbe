#pragma once
// Reading, validating, normalising and decomposing parts and grippers. Errors throw
// ebcs::InputError whose message names the file and the problem.
#include <optional>
#include <string>

#include "common/geometry/shape.h"

namespace ebcs {

// Parses WKT POLYGON or MULTIPOLYGON (holes allowed). `source` names the file in errors.
Shape parse_wkt(const std::string& text, const std::string& source);
// Writes canonical WKT (17 significant digits, so reading it back gives the same doubles).
std::string to_wkt(const Shape& shape);

// Checks: at least one polygon, every ring >= 3 distinct vertices, finite coordinates,
// non-zero area, no self-intersection (rings and holes, exact predicates), holes inside their
// outer ring. Orients outer rings CCW and holes CW, keeping each ring's first vertex first (so
// a ring written clockwise, i.e. the reversed WKT coordinate list, becomes exactly the ring
// written counter-clockwise: the same canonical WKT, part hash, decomposition and samples).
// Throws InputError naming `source`.
void validate_and_orient(Shape& shape, const std::string& source);

// Reads a file by extension: .wkt (or any text that parses as WKT), or a triangle mesh
// (.obj, .off, .stl) projected onto the xy plane as its silhouette (the union of its
// projected triangles). A UTF-8 byte order mark at the start of a text file is ignored. A
// folder or FIFO is refused, never opened (common/util/input_file.h); `kind` names the role
// in that message ("<path>: is a directory, not a part file").
Shape read_shape_file(const std::string& path, const std::string& kind = "shape file");

// Convex decomposition (triangulate with holes, then merge greedily while convex).
std::vector<ConvexPiece> convex_decomposition(const Shape& shape);

PreparedShape prepare_shape(Shape shape);

// The part in its rotation frame: translated so its rotation centre is the origin.
struct PartFrame {
  PreparedShape shape;   // translated part
  Vec2 rotation_center;  // in the part file's coordinates
  double rho = 0;        // max distance from the rotation centre to a vertex
};
Vec2 area_centroid(const Shape& shape);
// rotation_center: std::nullopt means the area centroid.
PartFrame make_part_frame(const Shape& part, std::optional<Vec2> rotation_center);

// The part's rotation constants. lambda of a convex piece (CCW, in the part's rotation frame):
// the Lipschitz constant of its support function h(n(phi)) about the origin, a bound on how
// fast the piece's overlap along any direction changes under rotation (<= its largest vertex
// distance <= rho; CollisionChecker::depth_and_clearance, lift.h's auto_theta_scale).
double support_rotation_lipschitz(const std::vector<Vec2>& convex_ccw);
std::vector<double> rotation_lipschitz(const PreparedShape& part);  // one per piece
double max_rotation_lipschitz(const PreparedShape& part);

}  // namespace ebcs
