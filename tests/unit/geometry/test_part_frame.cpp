#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "common/geometry/shape_io.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

Shape valid(const std::string& text) {
  Shape s = parse_wkt(text, "inline");
  validate_and_orient(s, "inline");
  return s;
}

TEST(PartFrame, CentroidOfRectangleAndLShape) {
  Vec2 c = area_centroid(valid("POLYGON((1 2, 5 2, 5 4, 1 4))"));
  EXPECT_NEAR(c.x, 3.0, 1e-12);
  EXPECT_NEAR(c.y, 3.0, 1e-12);
  // L: [0,2]x[0,1] (area 2, centroid (1, .5)) + [0,1]x[1,2] (area 1, centroid (.5, 1.5)).
  c = area_centroid(valid("POLYGON((0 0, 2 0, 2 1, 1 1, 1 2, 0 2))"));
  EXPECT_NEAR(c.x, (2 * 1.0 + 1 * 0.5) / 3, 1e-12);
  EXPECT_NEAR(c.y, (2 * 0.5 + 1 * 1.5) / 3, 1e-12);
}

TEST(PartFrame, CentroidHolesSubtractAndOrientationDoesNotMatter) {
  // 4x4 square at the origin minus the unit square [2,3]x[2,3] (area 16 - 1 = 15).
  const double ex = (16 * 2.0 - 1 * 2.5) / 15;
  Shape oriented = valid("POLYGON((0 0, 4 0, 4 4, 0 4), (2 2, 3 2, 3 3, 2 3))");
  Shape raw = parse_wkt("POLYGON((0 0, 0 4, 4 4, 4 0), (2 2, 3 2, 3 3, 2 3))", "raw");
  for (const Shape& s : {oriented, raw}) {
    Vec2 c = area_centroid(s);
    EXPECT_NEAR(c.x, ex, 1e-12);
    EXPECT_NEAR(c.y, ex, 1e-12);
  }
}

TEST(PartFrame, CentroidOfMultiPolygonIsAreaWeighted) {
  // Unit square centred (0.5, 0.5) and 2x2 square centred (11, 1).
  Vec2 c = area_centroid(valid("MULTIPOLYGON(((0 0, 1 0, 1 1, 0 1)), ((10 0, 12 0, 12 2, 10 2)))"));
  EXPECT_NEAR(c.x, (1 * 0.5 + 4 * 11.0) / 5, 1e-12);
  EXPECT_NEAR(c.y, (1 * 0.5 + 4 * 1.0) / 5, 1e-12);
}

TEST(PartFrame, CentroidFarFromOriginIsAccurate) {
  Vec2 c =
      area_centroid(valid("POLYGON((100000000 100000000, 100000001 100000000, 100000001 100000003, "
                          "100000000 100000003))"));
  EXPECT_NEAR(c.x, 100000000.5, 1e-6);
  EXPECT_NEAR(c.y, 100000001.5, 1e-6);
}

TEST(PartFrame, DefaultRotationCentreIsCentroid) {
  Shape s = valid("POLYGON((1 2, 5 2, 5 4, 1 4))");
  PartFrame f = make_part_frame(s, std::nullopt);
  EXPECT_NEAR(f.rotation_center.x, 3, 1e-12);
  EXPECT_NEAR(f.rotation_center.y, 3, 1e-12);
  EXPECT_NEAR(f.rho, std::sqrt(4.0 + 1.0), 1e-12);
  EXPECT_NEAR(area_centroid(f.shape.shape).x, 0, 1e-12);
  EXPECT_NEAR(area_centroid(f.shape.shape).y, 0, 1e-12);
  EXPECT_NEAR(f.shape.box.xmin, -2, 1e-12);
  EXPECT_NEAR(f.shape.box.xmax, 2, 1e-12);
  EXPECT_NEAR(f.shape.box.ymin, -1, 1e-12);
  EXPECT_NEAR(f.shape.box.ymax, 1, 1e-12);
  EXPECT_EQ(f.shape.pieces.size(), 1u);
  EXPECT_EQ(f.shape.wkt, to_wkt(f.shape.shape));
}

TEST(PartFrame, GivenRotationCentreAndRhoIncludesHoles) {
  Shape s = valid("POLYGON((0 0, 10 0, 10 10, 0 10), (1 1, 2 1, 2 2, 1 2))");
  PartFrame f = make_part_frame(s, Vec2{1, 1});
  EXPECT_EQ(f.rotation_center.x, 1);
  EXPECT_EQ(f.rotation_center.y, 1);
  EXPECT_NEAR(f.rho, std::hypot(9, 9), 1e-12);
  // The hole's corner (1, 1) is the new origin; the outer corner (0, 0) is now (-1, -1).
  const Ring& hole = f.shape.shape.polygons[0].holes[0];
  EXPECT_TRUE(std::any_of(hole.begin(), hole.end(), [](Vec2 v) { return v.x == 0 && v.y == 0; }));
  EXPECT_EQ(f.shape.shape.polygons[0].outer[0].x, -1);
  EXPECT_EQ(f.shape.shape.polygons[0].outer[0].y, -1);
  // Every vertex within rho, one at exactly rho.
  double m = 0;
  for (const Vec2& v : f.shape.shape.polygons[0].outer) m = std::max(m, std::hypot(v.x, v.y));
  EXPECT_DOUBLE_EQ(m, f.rho);
}

TEST(PartFrame, DataPartsHaveRhoAndCentroidAtOrigin) {
  for (int k = 1; k <= 7; ++k) {
    Shape s = read_shape_file(test::data_path("parts/obj" + std::to_string(k) + ".wkt"));
    PartFrame f = make_part_frame(s, std::nullopt);
    Vec2 c = area_centroid(f.shape.shape);
    EXPECT_NEAR(c.x, 0, 1e-9);
    EXPECT_NEAR(c.y, 0, 1e-9);
    EXPECT_GT(f.rho, 1.0);
    EXPECT_LT(f.rho, 100.0);
    EXPECT_FALSE(f.shape.pieces.empty());
  }
}

TEST(PartFrame, ZeroAreaThrows) { EXPECT_THROW(area_centroid(Shape{}), std::invalid_argument); }

}  // namespace
}  // namespace ebcs
