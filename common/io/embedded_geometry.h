#pragma once
// The part and gripper as every stage file carries them (group "geometry"), so a later stage
// can test poses against the exact shapes without the original input files.
#include <memory>
#include <string>

#include "common/collision/collision_checker.h"
#include "common/geometry/shape.h"

namespace ebcs {
namespace h5 {
class Group;
}

struct EmbeddedGeometry {
  // The part in its rotation frame (rotation centre at the origin); rotation_center is where
  // that centre was in the part file's coordinates.
  std::string part_wkt, gripper_wkt;
  std::string part_sha256, gripper_sha256;            // of the embedded WKT text
  std::string part_file, gripper_file;                // as given on the command line
  std::string part_file_sha256, gripper_file_sha256;  // of the input files' bytes
  Vec2 rotation_center;
  double rho = 0;
};

void write_geometry(const h5::Group& parent, const EmbeddedGeometry& g);
EmbeddedGeometry read_geometry(const h5::Group& parent);

// A checker for the embedded part (already in its rotation frame) and gripper, prepared
// exactly as sampling prepared them.
std::unique_ptr<CollisionChecker> make_scene_checker(
    const EmbeddedGeometry& geometry, const std::string& depth_backend = kDefaultDepthBackend);

}  // namespace ebcs
