#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "common/geometry/gripper_generator.h"
#include "common/geometry/shape_io.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

TEST(GripperGenerator, ParallelJawGeometry) {
  Shape s = parallel_jaw(3.0, 6.0, 14.0);
  ASSERT_EQ(s.polygons.size(), 2u);
  BBox left = bounding_box(s.polygons[0].outer), right = bounding_box(s.polygons[1].outer);
  EXPECT_DOUBLE_EQ(left.xmax, -7.0);  // inner faces at +-opening/2
  EXPECT_DOUBLE_EQ(right.xmin, 7.0);
  EXPECT_DOUBLE_EQ(right.xmin - left.xmax, 14.0);
  EXPECT_DOUBLE_EQ(left.xmin, -10.0);
  EXPECT_DOUBLE_EQ(right.xmax, 10.0);
  for (const BBox& b : {left, right}) {
    EXPECT_DOUBLE_EQ(b.ymin, -3.0);
    EXPECT_DOUBLE_EQ(b.ymax, 3.0);
  }
  for (const Polygon& p : s.polygons) {
    EXPECT_EQ(p.outer.size(), 4u);
    EXPECT_DOUBLE_EQ(signed_area(p.outer), 18.0);  // CCW, width * height
  }
  Shape v = s;
  EXPECT_NO_THROW(validate_and_orient(v, "jaw"));
  EXPECT_EQ(to_wkt(v), to_wkt(s));  // already normalised
  EXPECT_EQ(convex_decomposition(s).size(), 2u);
}

TEST(GripperGenerator, ParallelJawMatchesDataFigure) {
  Shape fig = read_shape_file(test::data_path("grippers/parallel_jaw_fig5.wkt"));
  Shape gen = parallel_jaw(10.9744 - 7.1834, 2 * 3.0614, 2 * 7.1834);
  ASSERT_EQ(fig.polygons.size(), 2u);
  BBox a = bounding_box(fig.polygons[1].outer), b = bounding_box(gen.polygons[1].outer);
  EXPECT_NEAR(a.xmin, b.xmin, 1e-12);
  EXPECT_NEAR(a.xmax, b.xmax, 1e-12);
  EXPECT_NEAR(a.ymax, b.ymax, 1e-12);
}

TEST(GripperGenerator, DiscFingersAreInscribedRegularPolygons) {
  const double r = 1.5;
  std::vector<Vec2> c = {{0, 0}, {5, -2}};
  Shape s = disc_fingers(r, c);
  ASSERT_EQ(s.polygons.size(), 2u);
  const int n = kDefaultDiscSegments;
  const double area = 0.5 * n * r * r * std::sin(2 * M_PI / n);
  for (size_t i = 0; i < 2; ++i) {
    const Ring& ring = s.polygons[i].outer;
    ASSERT_EQ(ring.size(), size_t(n));
    EXPECT_NEAR(signed_area(ring), area, 1e-12);
    EXPECT_LT(signed_area(ring), M_PI * r * r);  // inside the disc
    for (const Vec2& v : ring) EXPECT_NEAR(std::hypot(v.x - c[i].x, v.y - c[i].y), r, 1e-12);
  }
  EXPECT_NEAR(s.polygons[1].outer[0].x, 6.5, 1e-12);
  EXPECT_NEAR(s.polygons[1].outer[0].y, -2, 1e-12);
  Shape v = s;
  EXPECT_NO_THROW(validate_and_orient(v, "discs"));
  EXPECT_EQ(convex_decomposition(v).size(), 2u);
  EXPECT_EQ(disc_fingers(1, {{0, 0}}, 8).polygons[0].outer.size(), 8u);
}

TEST(GripperGenerator, RingCentres) {
  auto c = ring_centres(4, 2.0, 45.0);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR(c[0].x, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c[0].y, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c[1].x, -std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c[1].y, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c[2].x, -std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c[3].y, -std::sqrt(2.0), 1e-12);
  auto one = ring_centres(1, 3.0);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_DOUBLE_EQ(one[0].x, 3.0);
  EXPECT_DOUBLE_EQ(one[0].y, 0.0);
}

TEST(GripperGenerator, ParseCentres) {
  auto c = parse_centres(" 1,2; -3.5 , 4e1;");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].x, 1);
  EXPECT_EQ(c[0].y, 2);
  EXPECT_EQ(c[1].x, -3.5);
  EXPECT_EQ(c[1].y, 40);
  for (const char* bad : {"", "1", "1,", "1,2;3", "1 2", "a,b", "1,2,3", "nan,1", "1,2;;3,4"})
    EXPECT_THROW(parse_centres(bad), std::invalid_argument) << bad;
}

TEST(GripperGenerator, InvalidParametersThrow) {
  EXPECT_THROW(parallel_jaw(0, 1, 1), std::invalid_argument);
  EXPECT_THROW(parallel_jaw(1, -1, 1), std::invalid_argument);
  EXPECT_THROW(parallel_jaw(1, 1, 0), std::invalid_argument);
  EXPECT_THROW(parallel_jaw(1, NAN, 1), std::invalid_argument);
  EXPECT_THROW(disc_fingers(0, {{0, 0}}), std::invalid_argument);
  EXPECT_THROW(disc_fingers(1, {}), std::invalid_argument);
  EXPECT_THROW(disc_fingers(1, {{0, 0}}, 7), std::invalid_argument);
  EXPECT_THROW(ring_centres(0, 1), std::invalid_argument);
  EXPECT_THROW(ring_centres(3, -1), std::invalid_argument);
  try {
    parallel_jaw(1, 1, -2);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("opening"), std::string::npos);
  }
}

}  // namespace
}  // namespace ebcs
