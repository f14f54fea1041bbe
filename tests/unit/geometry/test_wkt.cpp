#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {

// Runs parse_wkt expecting an InputError; returns its message.
std::string wkt_error(const std::string& text, const std::string& source = "dir/input.wkt") {
  try {
    parse_wkt(text, source);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError for: " << text;
  return "";
}

bool same_shape(const Shape& a, const Shape& b) {
  auto same_ring = [](const Ring& r, const Ring& s) {
    if (r.size() != s.size()) return false;
    for (size_t i = 0; i < r.size(); ++i)
      if (std::memcmp(&r[i], &s[i], sizeof(Vec2)) != 0) return false;  // bitwise: -0 != 0
    return true;
  };
  if (a.polygons.size() != b.polygons.size()) return false;
  for (size_t i = 0; i < a.polygons.size(); ++i) {
    const Polygon &p = a.polygons[i], &q = b.polygons[i];
    if (!same_ring(p.outer, q.outer) || p.holes.size() != q.holes.size()) return false;
    for (size_t h = 0; h < p.holes.size(); ++h)
      if (!same_ring(p.holes[h], q.holes[h])) return false;
  }
  return true;
}

TEST(Wkt, ParsesPolygonAndDropsClosingVertex) {
  Shape s = parse_wkt("POLYGON((0 0, 4 0, 4 3, 0 3, 0 0))", "a.wkt");
  ASSERT_EQ(s.polygons.size(), 1u);
  ASSERT_EQ(s.polygons[0].outer.size(), 4u);
  EXPECT_TRUE(s.polygons[0].holes.empty());
  EXPECT_EQ(s.polygons[0].outer[2].x, 4.0);
  EXPECT_EQ(s.polygons[0].outer[2].y, 3.0);
}

TEST(Wkt, ClosingVertexIsOptional) {
  Shape s = parse_wkt("POLYGON((0 0, 4 0, 4 3, 0 3))", "a.wkt");
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].outer.size(), 4u);
}

TEST(Wkt, CaseInsensitiveWhitespaceAnywhereAndHoles) {
  Shape s = parse_wkt(
      "\n  polygon\t(\n ( 0 0 ,10 0,10 10,0 10,0 0 ) ,\n(2 2,2 4,4 4,4 2,2 2),(6 6, 6 7, 7 "
      "7)\n)\n ",
      "a.wkt");
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_EQ(s.polygons[0].outer.size(), 4u);
  ASSERT_EQ(s.polygons[0].holes.size(), 2u);
  EXPECT_EQ(s.polygons[0].holes[0].size(), 4u);
  EXPECT_EQ(s.polygons[0].holes[1].size(), 3u);
}

TEST(Wkt, ParsesMultiPolygonAndNumberForms) {
  Shape s = parse_wkt(
      "MultiPolygon(((-1.5e1 +2, -3. 4, .5 -6E-1)), ((1 1, 2 1, 2 2, 1 2, 1 1), (1.2 1.2, 1.2 1.8, "
      "1.8 1.8, 1.2 1.2)))",
      "m.wkt");
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_EQ(s.polygons[0].outer[0].x, -15.0);
  EXPECT_EQ(s.polygons[0].outer[0].y, 2.0);
  EXPECT_EQ(s.polygons[0].outer[1].x, -3.0);
  EXPECT_EQ(s.polygons[0].outer[2].x, 0.5);
  EXPECT_EQ(s.polygons[0].outer[2].y, -0.6);
  EXPECT_EQ(s.polygons[1].holes.size(), 1u);
  EXPECT_EQ(s.polygons[1].holes[0].size(), 3u);
}

TEST(Wkt, RoundTripIsExact) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (int trial = 0; trial < 50; ++trial) {
    Shape s;
    int np = 1 + trial % 3;
    for (int p = 0; p < np; ++p) {
      Polygon poly;
      for (int k = 0; k < 3 + trial % 7; ++k) poly.outer.push_back({u(rng), u(rng)});
      if (trial % 2)
        poly.holes.push_back({{u(rng) * 1e-12, u(rng)}, {1.0 / 3, -0.0}, {1e300, 5e-324}});
      s.polygons.push_back(poly);
    }
    std::string text = to_wkt(s);
    Shape back = parse_wkt(text, "rt.wkt");
    EXPECT_TRUE(same_shape(s, back)) << text;
    EXPECT_EQ(to_wkt(back), text);
  }
}

TEST(Wkt, CanonicalText) {
  Shape s;
  s.polygons.push_back({{{0, 0}, {1, 0}, {0, 0.1}}, {}});
  EXPECT_EQ(to_wkt(s), "POLYGON((0 0, 1 0, 0 0.10000000000000001, 0 0))");
  s.polygons.push_back({{{2, 0}, {3, 0}, {2, 1}}, {{{2.1, 0.1}, {2.1, 0.2}, {2.2, 0.1}}}});
  EXPECT_EQ(to_wkt(s),
            "MULTIPOLYGON(((0 0, 1 0, 0 0.10000000000000001, 0 0)), ((2 0, 3 0, 2 1, 2 0), "
            "(2.1000000000000001 0.10000000000000001, 2.1000000000000001 0.20000000000000001, "
            "2.2000000000000002 0.10000000000000001, 2.1000000000000001 0.10000000000000001)))");
  EXPECT_EQ(to_wkt(Shape{}), "POLYGON EMPTY");
}

TEST(Wkt, NotWktErrorsNameFileAndPosition) {
  for (const char* text :
       {"", "hello", "LINESTRING(0 0, 1 1)", "POLYGON(0 0, 1 0, 1 1)", "POLYGON((0 0, 1 0, 1 1)",
        "POLYGON((0 0, 1 0, 1 1)) trailing", "POLYGON((0 0 1, 1 0 1, 1 1 1))",
        "POLYGON((0 0, 1 x, 1 1))", "POLYGON((0 0, 1 0,, 1 1))", "POLYGON((0 0, 1e 0, 1 1))",
        "MULTIPOLYGON((0 0, 1 0, 1 1))", "POLYGON(())", "{\"type\": 1}"}) {
    std::string msg = wkt_error(text);
    EXPECT_NE(msg.find("dir/input.wkt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not WKT"), std::string::npos) << msg;
  }
  std::string msg = wkt_error("POLYGON((0 0, 1 0,\n 1 ; 1))");
  EXPECT_NE(msg.find("line 2, column 4"), std::string::npos) << msg;
  msg = wkt_error("CIRCLE(1 2 3)");
  EXPECT_NE(msg.find("unknown geometry keyword 'CIRCLE'"), std::string::npos) << msg;
}

TEST(Wkt, EmptyGeometry) {
  for (const char* text : {"POLYGON EMPTY", "polygon empty", "MULTIPOLYGON EMPTY"}) {
    std::string msg = wkt_error(text, "e.wkt");
    EXPECT_NE(msg.find("e.wkt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("empty geometry"), std::string::npos) << msg;
  }
}

TEST(Wkt, NonFiniteCoordinates) {
  for (const char* text : {"POLYGON((0 0, nan 0, 1 1))", "POLYGON((0 0, 1 -inf, 1 1))",
                           "POLYGON((0 0, 1 0, Infinity 1))", "POLYGON((0 0, 1 0, 1 1e999))"}) {
    std::string msg = wkt_error(text, "nf.wkt");
    EXPECT_NE(msg.find("nf.wkt"), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-finite coordinate"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace ebcs
