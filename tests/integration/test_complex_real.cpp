// The alpha complex of real parts and grippers lies inside the collision space: random points
// of simplices in A are poses in collision by the exact test. Also the complex file round trip.
#include <gtest/gtest.h>

#include <random>

#include "common/collision/collision_checker.h"
#include "common/io/complex_file.h"
#include "common/lift/lift.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"
#include "support/betti.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

struct Case {
  const char* part;
  const char* gripper;
};

class ComplexOnRealShapes : public ::testing::TestWithParam<Case> {};

TEST_P(ComplexOnRealShapes, AlphaComplexIsInsideTheCollisionSpace) {
  SampleStageOptions o;
  o.part_file = test::data_path(GetParam().part);
  o.gripper_file = test::data_path(GetParam().gripper);
  o.samples = 6000;
  o.seed = 3;
  SampleSet s = run_sample_stage(o);
  ComplexFile cf = run_triangulate_stage(s, TriangulateStageOptions());
  const Complex& c = cf.complex;
  EXPECT_EQ(cf.euler_whole, 0);
  EXPECT_EQ(c.euler_characteristic(), 0);

  PartFrame part = make_part_frame(read_shape_file(o.part_file), std::nullopt);
  PreparedShape gripper = prepare_shape(read_shape_file(o.gripper_file));
  CollisionChecker checker(part.shape.pieces, gripper.pieces);
  std::mt19937_64 g(9);
  std::exponential_distribution<double> e(1.0);
  int checked = 0, failures = 0;
  auto check = [&](const int32_t* v, const int8_t* sh, int k) {
    for (int trial = 0; trial < 3; ++trial) {
      double w[4], sum = 0;
      for (int i = 0; i < k; ++i) sum += (w[i] = e(g));
      std::array<double, 3> q = {0, 0, 0};
      for (int i = 0; i < k; ++i)
        for (int d = 0; d < 3; ++d)
          q[d] += w[i] / sum * (c.vertex_position[v[i]][d] + (d == 2 ? sh[i] * c.period : 0));
      ++checked;
      if (!checker.in_collision(unlift(q, c.theta_scale))) ++failures;
    }
  };
  for (size_t i = 0; i < c.num_tetrahedra(); i += 3)
    if (c.tetrahedron_in_alpha[i]) check(c.tetrahedra[i].data(), c.tetrahedron_shift[i].data(), 4);
  for (size_t i = 0; i < c.num_triangles(); i += 3)
    if (c.triangle_in_alpha[i]) check(c.triangles[i].data(), c.triangle_shift[i].data(), 3);
  for (size_t i = 0; i < c.num_edges(); i += 3)
    if (c.edge_in_alpha[i]) check(c.edges[i].data(), c.edge_shift[i].data(), 2);
  EXPECT_GT(checked, 3000);
  EXPECT_EQ(failures, 0);

  // Nothing with a frame vertex is in A (frame points are free poses).
  for (size_t i = 0; i < c.num_vertices(); ++i)
    if (c.vertex_sample[i] < 0) {
      EXPECT_FALSE(c.vertex_in_alpha[i]);
    }

  // The file round trip keeps every array.
  test::TempDir dir;
  write_complex(dir.file("complex.h5"), cf);
  ComplexFile back = read_complex(dir.file("complex.h5"));
  EXPECT_EQ(back.complex.tetrahedra, c.tetrahedra);
  EXPECT_EQ(back.complex.triangle_cofaces, c.triangle_cofaces);
  EXPECT_EQ(back.complex.edge_in_alpha, c.edge_in_alpha);
  EXPECT_EQ(back.samples_content_sha256, cf.samples_content_sha256);
  EXPECT_EQ(complex_content_sha256(back), complex_content_sha256(cf));
  EXPECT_EQ(back.geometry.part_wkt, cf.geometry.part_wkt);
}

INSTANTIATE_TEST_SUITE_P(Shapes, ComplexOnRealShapes,
                         ::testing::Values(Case{"parts/obj1.wkt", "grippers/parallel_jaw_fig5.wkt"},
                                           Case{"parts/obj4.wkt", "grippers/barrett_fig5.wkt"},
                                           Case{"parts/obj7.wkt", "grippers/zymark_fig5.wkt"},
                                           Case{"scenes/ring-spinning/part.wkt",
                                                "scenes/ring-spinning/gripper.wkt"}));

}  // namespace
}  // namespace ebcs
