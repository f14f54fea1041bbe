#include "common/collision/scene_checker.h"

#include "common/geometry/shape_io.h"

namespace ebcs {

std::unique_ptr<CollisionChecker> make_scene_checker(const EmbeddedGeometry& g,
                                                     const std::string& depth_backend) {
  PreparedShape part = prepare_shape(parse_wkt(g.part_wkt, "embedded part"));
  PreparedShape gripper = prepare_shape(parse_wkt(g.gripper_wkt, "embedded gripper"));
  return std::make_unique<CollisionChecker>(part.pieces, gripper.pieces, depth_backend);
}

}  // namespace ebcs
