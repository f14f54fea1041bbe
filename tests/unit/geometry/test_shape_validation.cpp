#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

std::vector<std::string> data_shape_files() {
  std::vector<std::string> files;
  for (int k = 1; k <= 7; ++k)
    files.push_back(test::data_path("parts/obj" + std::to_string(k) + ".wkt"));
  for (const auto& e : std::filesystem::directory_iterator(test::data_path("grippers")))
    if (e.path().extension() == ".wkt") files.push_back(e.path().string());
  for (const auto& e : std::filesystem::directory_iterator(test::data_path("scenes")))
    for (const char* f : {"part.wkt", "gripper.wkt"})
      if (std::filesystem::exists(e.path() / f)) files.push_back((e.path() / f).string());
  return files;
}

// Writes `text` to a file in `dir` and returns the InputError message of reading it.
std::string file_error(const test::TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.file(name);
  test::write_file(path, text);
  try {
    read_shape_file(path);
  } catch (const InputError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
    return msg;
  }
  ADD_FAILURE() << "no InputError for " << name << ": " << text;
  return "";
}

std::string shape_error(Shape s) {
  try {
    validate_and_orient(s, "shape.wkt");
  } catch (const InputError& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("shape.wkt"), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "no InputError for " << to_wkt(s);
  return "";
}

Shape wkt(const std::string& text) { return parse_wkt(text, "inline"); }

void expect_oriented(const Shape& s) {
  for (const Polygon& p : s.polygons) {
    EXPECT_GT(signed_area(p.outer), 0);
    for (const Ring& h : p.holes) EXPECT_LT(signed_area(h), 0);
  }
}

TEST(ShapeValidation, AllDataPartsAndGrippersAreValid) {
  auto files = data_shape_files();
  ASSERT_GE(files.size(), 7u + 7u + 8u);
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    Shape s;
    ASSERT_NO_THROW(s = read_shape_file(f));
    ASSERT_FALSE(s.polygons.empty());
    expect_oriented(s);
    for (const Polygon& p : s.polygons) {
      EXPECT_GE(p.outer.size(), 3u);
      // No repeated closing vertex, no consecutive duplicates.
      for (size_t i = 0; i < p.outer.size(); ++i) {
        Vec2 a = p.outer[i], b = p.outer[(i + 1) % p.outer.size()];
        EXPECT_FALSE(a.x == b.x && a.y == b.y);
      }
    }
  }
}

TEST(ShapeValidation, BadFilesThrowInputErrorNamingFileAndProblem) {
  test::TempDir dir;
  struct Case {
    const char* name;
    const char* text;
    const char* phrase;
  };
  const Case cases[] = {
      {"notwkt.wkt", "this is not a shape", "not WKT"},
      {"json.txt", "{\"polygon\": []}", "not WKT"},
      {"two.wkt", "POLYGON((0 0, 1 1, 0 0, 1 1, 0 0))", "fewer than 3 distinct vertices"},
      {"dup.wkt", "POLYGON((0 0, 0 0, 1 1, 1 1))", "fewer than 3 distinct vertices"},
      {"bowtie.wkt", "POLYGON((0 0, 2 2, 2 0, 0 2, 0 0))", "self-intersecting"},
      {"zero.wkt", "POLYGON((0 0, 1 1, 3 3, 0 0))", "zero area"},
      {"zero2.wkt", "POLYGON((0 0, 2 0, 5 0))", "zero area"},
      {"nan.wkt", "POLYGON((0 0, 1 0, nan 1, 0 0))", "non-finite coordinate"},
      {"empty.wkt", "POLYGON EMPTY", "empty geometry"},
      {"emptymulti.wkt", "MULTIPOLYGON EMPTY", "empty geometry"},
      {"unknown.xyz", "garbage", "unrecognised file type"},
      {"missing-hole.wkt", "POLYGON((0 0, 4 0, 4 4, 0 4), (5 5, 6 5, 6 6))",
       "lies outside its outer ring"},
  };
  for (const Case& c : cases) {
    std::string msg = file_error(dir, c.name, c.text);
    EXPECT_NE(msg.find(c.phrase), std::string::npos) << c.name << ": " << msg;
  }
  try {
    read_shape_file(dir.file("does-not-exist.wkt"));
    ADD_FAILURE() << "missing file accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does-not-exist.wkt"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(ShapeValidation, UnknownExtensionWithWktTextIsRead) {
  test::TempDir dir;
  test::write_file(dir.file("shape.data"), "POLYGON((0 0, 0 1, 1 1, 1 0))");
  Shape s = read_shape_file(dir.file("shape.data"));
  ASSERT_EQ(s.polygons.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(s.polygons[0].outer), 1.0);
}

TEST(ShapeValidation, OrientsOuterCcwAndHolesCw) {
  // Clockwise outer ring, counter-clockwise hole.
  Shape s = wkt("POLYGON((0 0, 0 10, 10 10, 10 0, 0 0), (2 2, 4 2, 4 4, 2 4, 2 2))");
  EXPECT_LT(signed_area(s.polygons[0].outer), 0);
  EXPECT_GT(signed_area(s.polygons[0].holes[0]), 0);
  validate_and_orient(s, "x");
  expect_oriented(s);
  EXPECT_DOUBLE_EQ(signed_area(s.polygons[0].outer), 100);
  EXPECT_DOUBLE_EQ(signed_area(s.polygons[0].holes[0]), -4);
  // Already oriented stays as is.
  Shape t = wkt("POLYGON((0 0, 10 0, 10 10, 0 10), (2 2, 2 4, 4 4, 4 2))");
  Shape t0 = t;
  validate_and_orient(t, "x");
  EXPECT_EQ(to_wkt(t), to_wkt(t0));
}

TEST(ShapeValidation, OrientationOfThinSliverIsConsistent) {
  // A nearly degenerate triangle: both input orientations give the same CCW ring.
  Shape s;
  s.polygons.push_back({{{0, 0}, {1e15, 1}, {2e15, 2 + 1e-15 * 4}}, {}});
  // Written clockwise as WKT lists it (the reversed coordinate list: WKT repeats the first
  // vertex last, so it stays first): the very same ring, hence the same canonical WKT.
  Shape r = s;
  std::reverse(r.polygons[0].outer.begin() + 1, r.polygons[0].outer.end());
  // Clockwise from another first vertex: the same cycle, counter-clockwise.
  Shape t = s;
  std::reverse(t.polygons[0].outer.begin(), t.polygons[0].outer.end());
  validate_and_orient(s, "x");
  validate_and_orient(r, "x");
  validate_and_orient(t, "x");
  EXPECT_EQ(to_wkt(s), to_wkt(r));
  const Ring& a = s.polygons[0].outer;
  Ring b = t.polygons[0].outer;
  ASSERT_EQ(a.size(), b.size());
  const auto start = std::find_if(b.begin(), b.end(),
                                  [&](const Vec2& v) { return v.x == a[0].x && v.y == a[0].y; });
  ASSERT_NE(start, b.end());
  std::rotate(b.begin(), start, b.end());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
  }
}

TEST(ShapeValidation, DropsDuplicatesAndClosingVertex) {
  Shape s;
  s.polygons.push_back(
      {{{0, 0}, {0, 0}, {1, 0}, {1, 1}, {1, 1}, {1, 1}, {0, 1}, {0, 0}, {0, 0}}, {}});
  validate_and_orient(s, "x");
  ASSERT_EQ(s.polygons[0].outer.size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(s.polygons[0].outer), 1.0);
}

TEST(ShapeValidation, SelfIntersectionVariants) {
  // Non-adjacent edges touching at a vertex (pinched ring).
  EXPECT_NE(shape_error(wkt("POLYGON((0 0, 2 0, 1 1, 2 2, 0 2, 1 1))")).find("self-intersecting"),
            std::string::npos);
  // A vertex touching the middle of another edge.
  EXPECT_NE(shape_error(wkt("POLYGON((0 0, 4 0, 4 4, 2 0.0, 0 4))")).find("self-intersecting"),
            std::string::npos);
  // Adjacent edges folding back (spike).
  EXPECT_NE(shape_error(wkt("POLYGON((0 0, 4 0, 4 4, 4 2, 0 4))")).find("self-intersecting"),
            std::string::npos);
  EXPECT_NE(shape_error(wkt("POLYGON((0 0, 4 0, 6 0, 2 0, 2 3))")).find("self-intersecting"),
            std::string::npos);
  // Overlapping collinear non-adjacent edges.
  EXPECT_NE(shape_error(wkt("POLYGON((0 0, 4 0, 4 1, 3 1, 3 0, 1 0, 1 1, 0 1))"))
                .find("self-intersecting"),
            std::string::npos);
  // Self-intersecting hole.
  EXPECT_NE(shape_error(wkt("POLYGON((0 0, 10 0, 10 10, 0 10), (2 2, 4 4, 4 2, 2 4))"))
                .find("self-intersecting"),
            std::string::npos);
  // A collinear (straight) vertex is fine, so is a triangle and a non-convex polygon.
  Shape ok = wkt("POLYGON((0 0, 2 0, 4 0, 4 4, 2 1, 0 4))");
  EXPECT_NO_THROW(validate_and_orient(ok, "x"));
  EXPECT_EQ(ok.polygons[0].outer.size(), 6u);
}

TEST(ShapeValidation, HoleProblems) {
  const std::string outer = "(0 0, 10 0, 10 10, 0 10, 0 0)";
  auto err = [&](const std::string& holes) {
    return shape_error(wkt("POLYGON(" + outer + ", " + holes + ")"));
  };
  EXPECT_NE(err("(8 8, 12 8, 12 12, 8 12)").find("crosses or touches its outer ring"),
            std::string::npos);
  EXPECT_NE(err("(0 5, 5 3, 5 7)").find("crosses or touches its outer ring"), std::string::npos);
  EXPECT_NE(err("(0 0, 10 0, 10 10, 0 10)").find("crosses or touches its outer ring"),
            std::string::npos);
  EXPECT_NE(err("(20 20, 21 20, 21 21)").find("lies outside its outer ring"), std::string::npos);
  EXPECT_NE(err("(1 1, 5 1, 5 5, 1 5), (4 4, 6 4, 6 6, 4 6)").find("cross or touch each other"),
            std::string::npos);
  EXPECT_NE(err("(1 1, 8 1, 8 8, 1 8), (2 2, 3 2, 3 3, 2 3)").find("nested holes"),
            std::string::npos);
}

TEST(ShapeValidation, MultiPolygonMessagesNameThePolygonAndOverlapIsAllowed) {
  Shape overlapping = wkt("MULTIPOLYGON(((0 0, 2 0, 2 2, 0 2)), ((1 1, 3 1, 3 3, 1 3)))");
  EXPECT_NO_THROW(validate_and_orient(overlapping, "x"));
  std::string msg =
      shape_error(wkt("MULTIPOLYGON(((0 0, 2 0, 2 2, 0 2)), ((0 0, 2 2, 2 0, 0 2)))"));
  EXPECT_NE(msg.find("polygon 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("self-intersecting"), std::string::npos) << msg;
  EXPECT_NE(shape_error(Shape{}).find("empty geometry"), std::string::npos);
  Shape nan;
  nan.polygons.push_back({{{0, 0}, {1, 0}, {std::nan(""), 1}}, {}});
  EXPECT_NE(shape_error(nan).find("non-finite"), std::string::npos);
}

}  // namespace
}  // namespace ebcs
