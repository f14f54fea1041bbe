#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

double shape_area(const Shape& s) {
  double a = 0;
  for (const Polygon& p : s.polygons) {
    a += signed_area(p.outer);
    for (const Ring& h : p.holes) a += signed_area(h);  // holes are clockwise: negative
  }
  return a;
}

std::string error_of(const std::string& path) {
  try {
    read_shape_file(path);
  } catch (const InputError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "no InputError for " << path;
  return "";
}

// A 4x4 square with a 2x2 square hole, as 8 triangles (mixed orientation, varying z).
const char* kSquareWithHoleObj = R"(# square with a hole
v 0 0 0.0
v 4 0 1.0
v 4 4 2.0
v 0 4 3.0
v 1 1 -1.0
v 3 1 0.5
v 3 3 0.25
v 1 3 7.0
f 1 2 6
f 1 5 6
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 8 5 4
)";

TEST(MeshReader, ObjSquareWithHoleGivesSilhouetteWithHole) {
  test::TempDir dir;
  test::write_file(dir.file("ring.obj"), kSquareWithHoleObj);
  Shape s = read_shape_file(dir.file("ring.obj"));
  ASSERT_EQ(s.polygons.size(), 1u);
  ASSERT_EQ(s.polygons[0].holes.size(), 1u);
  EXPECT_EQ(s.polygons[0].outer.size(), 4u);  // no collinear vertices left
  EXPECT_EQ(s.polygons[0].holes[0].size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(s.polygons[0].outer), 16.0);
  EXPECT_DOUBLE_EQ(signed_area(s.polygons[0].holes[0]), -4.0);
  EXPECT_DOUBLE_EQ(shape_area(s), 12.0);
  // Decomposes like any other shape, hole excluded.
  double sum = 0;
  for (const ConvexPiece& p : convex_decomposition(s)) sum += signed_area(p.vertices);
  EXPECT_NEAR(sum, 12.0, 1e-12);
}

TEST(MeshReader, ObjCubeWithQuadFacesAndVerticalFaces) {
  test::TempDir dir;
  test::write_file(dir.file("cube.OBJ"),
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                   "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  Shape s = read_shape_file(dir.file("cube.OBJ"));
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_TRUE(s.polygons[0].holes.empty());
  EXPECT_EQ(s.polygons[0].outer.size(), 4u);
  EXPECT_DOUBLE_EQ(shape_area(s), 1.0);
}

TEST(MeshReader, OffOverlappingAndSeparateTriangles) {
  test::TempDir dir;
  // Squares [0,2]^2 and [1,3]^2 (two triangles each, overlapping), a separate triangle far
  // away and a degenerate (vertical) triangle.
  test::write_file(dir.file("soup.off"),
                   "OFF\n13 7 0\n"
                   "0 0 0\n2 0 0\n2 2 0\n0 2 0\n"
                   "1 1 5\n3 1 5\n3 3 5\n1 3 5\n"
                   "10 10 0\n12 10 0\n10 11 0\n"
                   "20 20 0\n21 21 1\n"
                   "3 0 1 2\n3 0 2 3\n3 4 5 6\n3 4 6 7\n3 8 9 10\n3 11 12 11\n3 11 12 12\n");
  Shape s = read_shape_file(dir.file("soup.off"));
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_DOUBLE_EQ(shape_area(s), 4 + 4 - 1 + 1);
  size_t eight = 0, three = 0;
  for (const Polygon& p : s.polygons) {
    EXPECT_TRUE(p.holes.empty());
    eight += p.outer.size() == 8;
    three += p.outer.size() == 3;
  }
  EXPECT_EQ(eight, 1u);
  EXPECT_EQ(three, 1u);
}

TEST(MeshReader, AsciiStlTetrahedron) {
  test::TempDir dir;
  test::write_file(dir.file("tet.stl"), R"(solid tet
facet normal 0 0 -1
 outer loop
  vertex 0 0 0
  vertex 0 1 0
  vertex 1 0 0
 endloop
endfacet
facet normal 0 -1 0
 outer loop
  vertex 0 0 0
  vertex 1 0 0
  vertex 0 0 1
 endloop
endfacet
facet normal -1 0 0
 outer loop
  vertex 0 0 0
  vertex 0 0 1
  vertex 0 1 0
 endloop
endfacet
facet normal 1 1 1
 outer loop
  vertex 1 0 0
  vertex 0 1 0
  vertex 0 0 1
 endloop
endfacet
endsolid tet
)");
  Shape s = read_shape_file(dir.file("tet.stl"));
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].outer.size(), 3u);
  EXPECT_DOUBLE_EQ(shape_area(s), 0.5);
}

TEST(MeshReader, BinaryStl) {
  test::TempDir dir;
  const std::string path = dir.file("quad.stl");
  {
    std::ofstream out(path, std::ios::binary);
    char header[80] = {0};
    std::strcpy(header, "binary quad");
    out.write(header, 80);
    uint32_t n = 2;
    out.write(reinterpret_cast<const char*>(&n), 4);
    const float tris[2][12] = {{0, 0, 1, 0, 0, 0, 2, 0, 0, 2, 3, 0},
                               {0, 0, 1, 0, 0, 0, 2, 3, 0, 0, 3, 0}};
    for (const auto& t : tris) {
      out.write(reinterpret_cast<const char*>(t), sizeof t);
      uint16_t attr = 0;
      out.write(reinterpret_cast<const char*>(&attr), 2);
    }
  }
  Shape s = read_shape_file(path);
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].outer.size(), 4u);
  EXPECT_DOUBLE_EQ(shape_area(s), 6.0);
}

TEST(MeshReader, TrianglesTouchingAtAVertexGiveTwoPolygons) {
  test::TempDir dir;
  test::write_file(dir.file("bow.off"),
                   "OFF\n5 2 0\n0 0 0\n1 1 0\n0 2 0\n2 0 0\n2 2 0\n3 0 1 2\n3 1 3 4\n");
  Shape s = read_shape_file(dir.file("bow.off"));
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_DOUBLE_EQ(shape_area(s), 2.0);
}

TEST(MeshReader, HoleTouchingTheOutlineAtAVertexIsRejectedClearly) {
  // The silhouette is a valid region, but its hole touches the outer boundary at (2, 0):
  // a pinched ring, which the Shape type (simple rings, holes strictly inside) cannot hold.
  test::TempDir dir;
  test::write_file(dir.file("pinch.off"),
                   "OFF\n7 6 0\n0 0 0\n2 0 0\n4 0 0\n4 4 0\n0 4 0\n3 2 0\n1 2 0\n"
                   "3 0 1 6\n3 1 2 5\n3 2 3 5\n3 3 4 6\n3 3 6 5\n3 4 0 6\n");
  std::string msg = error_of(dir.file("pinch.off"));
  EXPECT_NE(msg.find("hole 1 crosses or touches its outer ring"), std::string::npos) << msg;
}

TEST(MeshReader, Errors) {
  test::TempDir dir;
  EXPECT_NE(error_of(dir.file("missing.obj")).find("cannot open"), std::string::npos);
  test::write_file(dir.file("points.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_NE(error_of(dir.file("points.obj")).find("no triangles"), std::string::npos);
  test::write_file(dir.file("flat.off"), "OFF\n3 1 0\n0 0 0\n0 0 1\n0 0 2\n3 0 1 2\n");
  EXPECT_NE(error_of(dir.file("flat.off")).find("zero area"), std::string::npos);
  test::write_file(dir.file("bad.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  error_of(dir.file("bad.off"));
  test::write_file(dir.file("bad-index.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  error_of(dir.file("bad-index.off"));
  test::write_file(dir.file("garbage.stl"), "this is not an stl file at all");
  error_of(dir.file("garbage.stl"));
}

}  // namespace
}  // namespace ebcs
