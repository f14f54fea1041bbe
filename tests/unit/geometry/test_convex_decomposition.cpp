#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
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
  std::sort(files.begin(), files.end());
  return files;
}

Shape valid(const std::string& text) {
  Shape s = parse_wkt(text, "inline");
  validate_and_orient(s, "inline");
  return s;
}

double piece_area(const ConvexPiece& p) { return signed_area(p.vertices); }

double polygon_area(const Polygon& p) {
  double a = std::abs(signed_area(p.outer));
  for (const Ring& h : p.holes) a -= std::abs(signed_area(h));
  return a;
}

// Strictly convex, counter-clockwise, no repeated or collinear vertices, box filled.
void expect_convex_ccw(const ConvexPiece& p) {
  const size_t n = p.vertices.size();
  ASSERT_GE(n, 3u);
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = p.vertices[i], b = p.vertices[(i + 1) % n], c = p.vertices[(i + 2) % n];
    EXPECT_GT(cross(b - a, c - b), 0) << "vertex " << (i + 1) % n << " is not a left turn";
  }
  EXPECT_GT(piece_area(p), 0);
  BBox b = bounding_box(p.vertices);
  EXPECT_EQ(p.box.xmin, b.xmin);
  EXPECT_EQ(p.box.xmax, b.xmax);
  EXPECT_EQ(p.box.ymin, b.ymin);
  EXPECT_EQ(p.box.ymax, b.ymax);
  EXPECT_LT(p.box.xmin, p.box.xmax);
}

double segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  Vec2 d = b - a;
  double t = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
  Vec2 q = a + t * d;
  return std::hypot(p.x - q.x, p.y - q.y);
}

bool in_ring(const Ring& r, Vec2 p) {  // crossing number
  bool in = false;
  for (size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    if ((r[i].y > p.y) != (r[j].y > p.y) &&
        p.x < (r[j].x - r[i].x) * (p.y - r[i].y) / (r[j].y - r[i].y) + r[i].x)
      in = !in;
  }
  return in;
}

bool in_polygon(const Polygon& poly, Vec2 p) {
  if (!in_ring(poly.outer, p)) return false;
  for (const Ring& h : poly.holes)
    if (in_ring(h, p)) return false;
  return true;
}

double boundary_distance(const Shape& s, Vec2 p) {
  double d = INFINITY;
  auto ring = [&](const Ring& r) {
    for (size_t i = 0; i < r.size(); ++i)
      d = std::min(d, segment_distance(p, r[i], r[(i + 1) % r.size()]));
  };
  for (const Polygon& poly : s.polygons) {
    ring(poly.outer);
    for (const Ring& h : poly.holes) ring(h);
  }
  return d;
}

bool in_piece(const ConvexPiece& piece, Vec2 p) {
  const size_t n = piece.vertices.size();
  for (size_t i = 0; i < n; ++i)
    if (cross(piece.vertices[(i + 1) % n] - piece.vertices[i], p - piece.vertices[i]) < 0)
      return false;
  return true;
}

// Checks the decomposition's union against the shape on random points away from its boundary.
void check_cover(const Shape& s, const std::vector<ConvexPiece>& pieces, int samples,
                 unsigned seed) {
  std::vector<Vec2> all;
  for (const Polygon& p : s.polygons) all.insert(all.end(), p.outer.begin(), p.outer.end());
  BBox box = bounding_box(all);
  const double margin = 0.05 * std::max(box.xmax - box.xmin, box.ymax - box.ymin);
  const double eps = 1e-7 * margin;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(box.xmin - margin, box.xmax + margin),
      uy(box.ymin - margin, box.ymax + margin);
  // Every other point in one polygon's own box (a little larger), in turn: thin shapes (the
  // plates of data/scenes/thin-cup-0.01 cover 1% of their box) get points inside too.
  std::vector<BBox> boxes;
  for (const Polygon& p : s.polygons) boxes.push_back(bounding_box(p.outer));
  std::uniform_real_distribution<double> unit(0, 1);
  int inside = 0, outside = 0;
  for (int k = 0; k < samples; ++k) {
    Vec2 p{ux(rng), uy(rng)};
    if (k % 2) {
      const BBox& b = boxes[size_t(k / 2) % boxes.size()];
      const double mx = 0.1 * (b.xmax - b.xmin), my = 0.1 * (b.ymax - b.ymin);
      p = {b.xmin - mx + (b.xmax - b.xmin + 2 * mx) * unit(rng),
           b.ymin - my + (b.ymax - b.ymin + 2 * my) * unit(rng)};
    }
    if (boundary_distance(s, p) < eps) continue;
    bool in_shape = std::any_of(s.polygons.begin(), s.polygons.end(),
                                [&](const Polygon& poly) { return in_polygon(poly, p); });
    int count = int(std::count_if(pieces.begin(), pieces.end(),
                                  [&](const ConvexPiece& c) { return in_piece(c, p); }));
    if (in_shape) {
      ++inside;
      EXPECT_GE(count, 1) << "point (" << p.x << ", " << p.y << ") inside the shape in no piece";
    } else {
      ++outside;
      EXPECT_EQ(count, 0) << "point (" << p.x << ", " << p.y << ") outside the shape in a piece";
    }
  }
  EXPECT_GT(inside, samples / 50);
  EXPECT_GT(outside, samples / 50);
}

TEST(ConvexDecomposition, AllDataShapes) {
  for (const std::string& f : data_shape_files()) {
    SCOPED_TRACE(f);
    Shape s = read_shape_file(f);
    std::vector<ConvexPiece> pieces = convex_decomposition(s);
    ASSERT_FALSE(pieces.empty());
    for (const ConvexPiece& p : pieces) expect_convex_ccw(p);
    // Per polygon (polygons of a gripper may overlap): the pieces tile it exactly.
    size_t total = 0;
    for (const Polygon& poly : s.polygons) {
      Shape one;
      one.polygons.push_back(poly);
      std::vector<ConvexPiece> own = convex_decomposition(one);
      total += own.size();
      double sum = 0;
      for (const ConvexPiece& p : own) sum += piece_area(p);
      EXPECT_NEAR(sum, polygon_area(poly), 1e-9 * polygon_area(poly));
      // Hertel-Mehlhorn: far fewer pieces than triangles for these polygons.
      size_t vertices = poly.outer.size();
      for (const Ring& h : poly.holes) vertices += h.size();
      EXPECT_LE(own.size(), vertices - 2);
      if (poly.holes.empty()) {
        // Hertel-Mehlhorn leaves only essential diagonals, at most two per reflex vertex.
        size_t reflex = 0;
        const Ring& r = poly.outer;
        for (size_t i = 0; i < r.size(); ++i) {
          Vec2 a = r[(i + r.size() - 1) % r.size()], b = r[i], c = r[(i + 1) % r.size()];
          reflex += cross(b - a, c - b) < 0;
        }
        EXPECT_LE(own.size(), 2 * reflex + 1);
      }
    }
    EXPECT_EQ(total, pieces.size());
    check_cover(s, pieces, 3000, 7);
  }
}

// Edges cut at points exactly on them (a CAD export's cuts) give the pieces of the uncut
// polygon: the cuts are taken out before the triangulation.
TEST(ConvexDecomposition, EdgesCutExactlyGiveThePiecesOfTheUncutPolygon) {
  const std::vector<std::string> uncut = {"POLYGON((0 0, 4 0, 4 1, 1 1, 1 4, 0 4))",
                                          "POLYGON((0 0, 8 0, 8 8, 6 8, 6 2, 2 2, 2 8, 0 8))"};
  const std::vector<std::string> cut = {
      "POLYGON((0 0, 1 0, 2 0, 3 0, 4 0, 4 0.5, 4 1, 3 1, 2 1, 1 1, 1 2, 1 3, 1 4, 0.5 4, 0 4, "
      "0 3, 0 2, 0 1))",
      "POLYGON((0 0, 2 0, 4 0, 6 0, 8 0, 8 2, 8 4, 8 6, 8 8, 7 8, 6 8, 6 6, 6 4, 6 2, 5 2, 4 2, "
      "3 2, 2 2, 2 4, 2 6, 2 8, 1 8, 0 8, 0 6, 0 4, 0 2))"};
  for (size_t k = 0; k < uncut.size(); ++k) {
    const auto a = convex_decomposition(valid(uncut[k]));
    const auto b = convex_decomposition(valid(cut[k]));
    ASSERT_EQ(a.size(), b.size()) << cut[k];
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].vertices.size(), b[i].vertices.size()) << cut[k];
      for (size_t j = 0; j < a[i].vertices.size(); ++j) {
        EXPECT_EQ(a[i].vertices[j].x, b[i].vertices[j].x) << cut[k];
        EXPECT_EQ(a[i].vertices[j].y, b[i].vertices[j].y) << cut[k];
      }
    }
  }
}

TEST(ConvexDecomposition, ConvexPolygonIsOnePieceWithoutCollinearVertices) {
  Shape s = valid("POLYGON((0 0, 1 0, 2 0, 2 1, 2 2, 0 2))");
  auto pieces = convex_decomposition(s);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].vertices.size(), 4u);
  expect_convex_ccw(pieces[0]);
  EXPECT_DOUBLE_EQ(piece_area(pieces[0]), 4.0);
  // A regular 64-gon stays one piece.
  Polygon disc;
  for (int k = 0; k < 64; ++k)
    disc.outer.push_back({3 * std::cos(2 * M_PI * k / 64), 3 * std::sin(2 * M_PI * k / 64)});
  Shape d;
  d.polygons.push_back(disc);
  validate_and_orient(d, "disc");
  EXPECT_EQ(convex_decomposition(d).size(), 1u);
}

TEST(ConvexDecomposition, LShapeIsTwoPieces) {
  Shape s = valid("POLYGON((0 0, 2 0, 2 1, 1 1, 1 2, 0 2))");
  auto pieces = convex_decomposition(s);
  EXPECT_EQ(pieces.size(), 2u);
  double sum = 0;
  for (const auto& p : pieces) {
    expect_convex_ccw(p);
    sum += piece_area(p);
  }
  EXPECT_DOUBLE_EQ(sum, 3.0);
  check_cover(s, pieces, 2000, 3);
}

TEST(ConvexDecomposition, HolesAreExcluded) {
  Shape s = valid("POLYGON((0 0, 10 0, 10 10, 0 10), (3 3, 7 3, 7 7, 3 7), (8 8, 9 8, 9 9))");
  auto pieces = convex_decomposition(s);
  double sum = 0;
  for (const auto& p : pieces) {
    expect_convex_ccw(p);
    sum += piece_area(p);
    EXPECT_FALSE(in_piece(p, {5, 5}));
    EXPECT_FALSE(in_piece(p, {8.7, 8.3}));
  }
  EXPECT_NEAR(sum, 100 - 16 - 0.5, 1e-12);
  check_cover(s, pieces, 4000, 11);
}

TEST(ConvexDecomposition, OverlappingGripperPolygonsKeepTheirOwnPieces) {
  Shape s = valid("MULTIPOLYGON(((0 0, 2 0, 2 2, 0 2)), ((1 1, 3 1, 3 3, 1 3)))");
  auto pieces = convex_decomposition(s);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_DOUBLE_EQ(piece_area(pieces[0]) + piece_area(pieces[1]), 8.0);
  check_cover(s, pieces, 2000, 5);
}

// A ring's corners with each edge bent outward into a shallow arc of `per_edge` pieces (a CAD
// export's tessellated curves), in the ring's own order.
Ring arcs(const std::vector<Vec2>& corners, int per_edge, double bulge) {
  Ring r;
  const double area = signed_area(corners), side = area > 0 ? 1.0 : -1.0;
  for (size_t i = 0; i < corners.size(); ++i) {
    const Vec2 a = corners[i], b = corners[(i + 1) % corners.size()];
    const Vec2 d = b - a, out{side * d.y, -side * d.x};
    for (int j = 0; j < per_edge; ++j) {
      const double t = double(j) / per_edge, h = 4 * bulge * t * (1 - t);
      r.push_back({a.x + t * d.x + h * out.x, a.y + t * d.y + h * out.y});
    }
  }
  return r;
}

// Polygons of more than 256 vertices are triangulated with all their points at once (not
// ring by ring along the outline): convex pieces that tile the polygon, as few as
// Hertel-Mehlhorn leaves, holes left out.
TEST(ConvexDecomposition, LargeOutlinesTileTheirPolygon) {
  Polygon u;  // a U of 8 corners, 100 vertices an edge
  u.outer = arcs({{0, 0}, {6, 0}, {6, 4}, {5, 4}, {5, 1}, {1, 1}, {1, 4}, {0, 4}}, 100, 0.01);
  Polygon holed;  // a square with a square hole, 200 vertices a ring
  holed.outer = arcs({{10, 0}, {14, 0}, {14, 4}, {10, 4}}, 50, 0.02);
  // The hole's edges bulge into the hole: the material's side of them is convex.
  Ring hole = arcs({{11, 1}, {11, 3}, {13, 3}, {13, 1}}, 50, -0.02);
  holed.holes.push_back(hole);
  for (const Polygon& poly : {u, holed}) {
    Shape s;
    s.polygons.push_back(poly);
    validate_and_orient(s, "arcs");
    const std::vector<ConvexPiece> pieces = convex_decomposition(s);
    ASSERT_FALSE(pieces.empty());
    double sum = 0;
    for (const ConvexPiece& p : pieces) {
      expect_convex_ccw(p);
      sum += piece_area(p);
    }
    EXPECT_NEAR(sum, polygon_area(s.polygons[0]), 1e-9 * polygon_area(s.polygons[0]));
    // Only the U's two inner corners are reflex (Hertel-Mehlhorn leaves at most two pieces a
    // reflex vertex, and one more), and the holed square's four hole corners.
    EXPECT_LE(pieces.size(), poly.holes.empty() ? 5u : 12u);
    check_cover(s, pieces, 4000, 11);
  }
}

TEST(ConvexDecomposition, PrepareShapeFillsEverything) {
  Shape s = read_shape_file(test::data_path("grippers/parallel_jaw_fig5.wkt"));
  PreparedShape p = prepare_shape(s);
  EXPECT_EQ(p.wkt, to_wkt(s));
  EXPECT_EQ(to_wkt(p.shape), to_wkt(s));
  EXPECT_EQ(p.pieces.size(), 2u);
  EXPECT_DOUBLE_EQ(p.box.xmin, -10.9744);
  EXPECT_DOUBLE_EQ(p.box.xmax, 10.9744);
  EXPECT_DOUBLE_EQ(p.box.ymin, -3.0614);
  EXPECT_DOUBLE_EQ(p.box.ymax, 3.0614);
  for (const auto& piece : p.pieces) {
    EXPECT_GE(piece.box.xmin, p.box.xmin);
    EXPECT_LE(piece.box.xmax, p.box.xmax);
  }
}

}  // namespace
}  // namespace ebcs
