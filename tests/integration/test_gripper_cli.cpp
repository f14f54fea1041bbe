// ebcs-gripper end to end: outputs, exit codes, --config.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "common/geometry/shape_io.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

std::string exe() { return test::bin_path("ebcs-gripper"); }

double area(const Shape& s) {
  double a = 0;
  for (const Polygon& p : s.polygons) a += signed_area(p.outer);
  return a;
}

TEST(GripperCli, ParallelJaw) {
  test::TempDir dir;
  const std::string out = dir.file("jaw.wkt");
  auto r = test::run_command(exe() + " parallel-jaw --jaw-width 3 --jaw-height 6 --opening 14 -o " +
                             out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Shape s = read_shape_file(out);
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_DOUBLE_EQ(area(s), 36.0);
  EXPECT_DOUBLE_EQ(bounding_box(s.polygons[1].outer).xmin - bounding_box(s.polygons[0].outer).xmax,
                   14.0);
  // Only the output is left in the folder (the temporary file was renamed).
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) ++files, (void)e;
  EXPECT_EQ(files, 1);
}

TEST(GripperCli, DiscsOnARingAndAtCentres) {
  test::TempDir dir;
  auto r = test::run_command(exe() +
                             " discs --radius 1 --ring 4 --ring-radius 3 --phase 45 "
                             "--segments 16 -q -o " +
                             dir.file("ring.wkt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");  // --quiet
  Shape s = read_shape_file(dir.file("ring.wkt"));
  ASSERT_EQ(s.polygons.size(), 4u);
  EXPECT_EQ(s.polygons[0].outer.size(), 16u);
  EXPECT_NEAR(area(s), 4 * 0.5 * 16 * std::sin(2 * M_PI / 16), 1e-12);
  r = test::run_command(exe() + " discs --radius 0.5 --centers '0,0; 2,1' -o " + dir.file("c.wkt"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  s = read_shape_file(dir.file("c.wkt"));
  ASSERT_EQ(s.polygons.size(), 2u);
  EXPECT_EQ(s.polygons[0].outer.size(), 64u);
}

TEST(GripperCli, ExitCodes) {
  test::TempDir dir;
  const std::string o = " -o " + dir.file("x.wkt");
  EXPECT_EQ(test::run_command(exe() + " --help").exit_code, 0);
  EXPECT_EQ(test::run_command(exe() + " --version").exit_code, 0);
  EXPECT_EQ(test::run_command(exe()).exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + " parallel-jaw --jaw-width 3 --opening 1" + o).exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + " parallel-jaw --jaw-width 3 --jaw-height 1 --opening 0" + o)
                .exit_code,
            2);
  EXPECT_EQ(test::run_command(exe() + " discs --radius 1" + o).exit_code, 2);
  EXPECT_EQ(test::run_command(exe() + " discs --radius 1 --ring 3" + o).exit_code, 2);
  EXPECT_EQ(
      test::run_command(exe() + " discs --radius 1 --centers 1,2 --ring 3 --ring-radius 1" + o)
          .exit_code,
      2);
  EXPECT_EQ(test::run_command(exe() + " discs --radius 1 --centers 1,2 --segments 7" + o).exit_code,
            2);
  EXPECT_FALSE(test::file_exists(dir.file("x.wkt")));
}

TEST(GripperCli, ExampleConfig) {
  test::TempDir dir;
  const std::string out = dir.file("from-config.wkt");
  auto r = test::run_command(exe() + " --config " +
                             test::source_path("configs/gripper-parallel-jaw.toml") +
                             " parallel-jaw -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  Shape s = read_shape_file(out);
  Shape fig = read_shape_file(test::data_path("grippers/parallel_jaw_fig5.wkt"));
  ASSERT_EQ(s.polygons.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    BBox a = bounding_box(s.polygons[i].outer), b = bounding_box(fig.polygons[i].outer);
    EXPECT_NEAR(a.xmin, b.xmin, 1e-3);
    EXPECT_NEAR(a.xmax, b.xmax, 1e-3);
    EXPECT_NEAR(a.ymin, b.ymin, 1e-3);
    EXPECT_NEAR(a.ymax, b.ymax, 1e-3);
  }
}

}  // namespace
}  // namespace ebcs
