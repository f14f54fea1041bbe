#include "common/io/embedded_geometry.h"

#include "common/io/hdf5_file.h"

namespace ebcs {

void write_geometry(const h5::Group& parent, const EmbeddedGeometry& s) {
  h5::Group g = parent.create_group("geometry");
  g.write_string("part_wkt", s.part_wkt);
  g.write_string("gripper_wkt", s.gripper_wkt);
  g.set_attr("part_sha256", s.part_sha256);
  g.set_attr("gripper_sha256", s.gripper_sha256);
  g.set_attr("part_file", s.part_file);
  g.set_attr("gripper_file", s.gripper_file);
  g.set_attr("part_file_sha256", s.part_file_sha256);
  g.set_attr("gripper_file_sha256", s.gripper_file_sha256);
  g.set_attr("rotation_center_x", s.rotation_center.x);
  g.set_attr("rotation_center_y", s.rotation_center.y);
  g.set_attr("rho", s.rho);
}

EmbeddedGeometry read_geometry(const h5::Group& parent) {
  h5::Group g = parent.open_group("geometry");
  EmbeddedGeometry s;
  s.part_wkt = g.read_string("part_wkt");
  s.gripper_wkt = g.read_string("gripper_wkt");
  s.part_sha256 = g.attr_string("part_sha256");
  s.gripper_sha256 = g.attr_string("gripper_sha256");
  s.part_file = g.attr_string("part_file");
  s.gripper_file = g.attr_string("gripper_file");
  s.part_file_sha256 = g.attr_string("part_file_sha256");
  s.gripper_file_sha256 = g.attr_string("gripper_file_sha256");
  s.rotation_center = {g.attr_double("rotation_center_x"), g.attr_double("rotation_center_y")};
  s.rho = g.attr_double("rho");
  return s;
}

}  // namespace ebcs
