#pragma once
// Writes and reads the part and gripper every stage file carries (group "geometry"; the record
// is common/geometry/embedded_geometry.h).
#include "common/geometry/embedded_geometry.h"

namespace ebcs {
namespace h5 {
class Group;
}

void write_geometry(const h5::Group& parent, const EmbeddedGeometry& g);
EmbeddedGeometry read_geometry(const h5::Group& parent);

}  // namespace ebcs
