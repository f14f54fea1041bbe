#pragma once
// The part and gripper as every stage file carries them (common/io/embedded_geometry.h writes
// and reads them as the group "geometry"), so a later stage can test poses against the exact
// shapes without the original input files.
#include <string>

#include "common/geometry/shape.h"

namespace ebcs {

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

}  // namespace ebcs
