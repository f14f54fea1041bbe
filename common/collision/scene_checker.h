#pragma once
// The collision checker of an embedded scene (the part already in its rotation frame, and the
// gripper, as stage files carry them), prepared exactly as sampling prepared them.
#include <memory>
#include <string>

#include "common/collision/collision_checker.h"
#include "common/geometry/embedded_geometry.h"

namespace ebcs {

std::unique_ptr<CollisionChecker> make_scene_checker(
    const EmbeddedGeometry& geometry, const std::string& depth_backend = kDefaultDepthBackend);

}  // namespace ebcs
