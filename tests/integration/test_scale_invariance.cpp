// Scale invariance (issue 14): a scene scaled by 1e-9 or 1e9 gives the scaled answer. The
// default --eps is relative to the scene (common/lift/lift.h), and the triangulation's
// padding checks scale with the geometry, so the bundled cup scene with every coordinate
// multiplied by k must give the same cages with k times the energies and positions (same
// angles). With the absolute 1e-6 of earlier versions the 1e-9 scene kept no sample at all.
// And a part 1e-9 across in the normal-sized cup (a theta period far shorter than the sample
// spacing) must end quickly: an error or a result, never a hang (it once spent hours in the
// left-out-copy checks, visiting each of the millions of periods a frame cell's sphere spans).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/geometry/shape_io.h"
#include "common/io/samples_file.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

// The scene's file with every coordinate multiplied by k, written as WKT into dir.
std::string scaled_copy(const std::string& file, double k, const test::TempDir& dir,
                        const std::string& name) {
  Shape s = read_shape_file(file);
  for (Polygon& p : s.polygons) {
    for (Vec2& v : p.outer) v = k * v;
    for (Ring& h : p.holes)
      for (Vec2& v : h) v = k * v;
  }
  const std::string out = dir.file(name);
  test::write_file(out, to_wkt(s));
  return out;
}

struct CageRow {
  double x, y, theta_deg, energy;
};

std::vector<CageRow> read_cages(const std::string& csv) {
  std::istringstream in(test::read_file(csv));
  std::string line;
  std::getline(in, line);  // header
  std::vector<CageRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) f.push_back(c);
    if (f.size() < 7) continue;
    rows.push_back({std::stod(f[3]), std::stod(f[4]), std::stod(f[5]), std::stod(f[6])});
  }
  return rows;
}

struct RunResult {
  test::CommandResult r;
  std::vector<CageRow> cages;
  double eps = 0, u_t = 0;  // as the run recorded them (samples.h5, summary.json)
};

// ebcs-synthesize into `out` with `args` after the files; a timeout turns a hang into a
// failure instead of stalling the suite.
RunResult run_synthesize(const std::string& part, const std::string& gripper,
                         const std::string& out, const std::string& args) {
  RunResult run;
  run.r = test::run_command("timeout 120 " + test::bin_path("ebcs-synthesize") + " -q -p " + part +
                            " -g " + gripper + " -o " + out + " " + args);
  if (run.r.exit_code == 0) {
    run.cages = read_cages(out + "/cages.csv");
    run.eps = read_samples(out + "/samples.h5").params.eps;
    const std::string s = test::read_file(out + "/summary.json");
    const size_t at = s.find("\"u_t\": ");
    if (at != std::string::npos) run.u_t = std::stod(s.substr(at + 7));
  }
  return run;
}

// ebcs-synthesize at 3,000 samples with u_t = 0.5 k (u_t is an energy the user gives: it
// scales with the scene like every other absolute value).
RunResult synthesize(const std::string& part, const std::string& gripper, double k,
                     const test::TempDir& dir, const std::string& name,
                     const std::string& extra = "") {
  char ut[64];
  std::snprintf(ut, sizeof ut, "%.17g", 0.5 * k);
  return run_synthesize(part, gripper, dir.file(name),
                        std::string("-n 3000 --min-energy ") + ut + " " + extra);
}

// The scaled run's cages are the base run's, energies and positions k times theirs (relative
// `tol`), angles the same (`theta_tol` degrees).
void expect_scaled_cages(const RunResult& base, const RunResult& run, double k, double tol,
                         double theta_tol) {
  ASSERT_EQ(run.cages.size(), base.cages.size()) << run.r.output;
  for (size_t i = 0; i < base.cages.size(); ++i) {
    const CageRow& a = base.cages[i];
    const CageRow& b = run.cages[i];
    EXPECT_NEAR(b.energy / k, a.energy, tol * std::fabs(a.energy)) << "cage " << i;
    EXPECT_NEAR(b.x / k, a.x, tol * (1 + std::fabs(a.x))) << "cage " << i;
    EXPECT_NEAR(b.y / k, a.y, tol * (1 + std::fabs(a.y))) << "cage " << i;
    EXPECT_NEAR(b.theta_deg, a.theta_deg, theta_tol) << "cage " << i;
  }
}

TEST(ScaleInvariance, ScaledCupGivesScaledCages) {
  const test::TempDir dir;
  const std::string part = test::data_path("scenes/cup/part.wkt");
  const std::string gripper = test::data_path("scenes/cup/gripper.wkt");
  const RunResult base = synthesize(part, gripper, 1, dir, "base");
  ASSERT_EQ(base.r.exit_code, 0) << base.r.output;
  ASSERT_FALSE(base.cages.empty()) << "the unscaled cup has no cage at 3,000 samples";
  for (double k : {1e-9, 1e9}) {
    SCOPED_TRACE("scale " + std::to_string(k));
    const std::string tag = k < 1 ? "small" : "large";
    const RunResult run =
        synthesize(scaled_copy(part, k, dir, tag + "-part.wkt"),
                   scaled_copy(gripper, k, dir, tag + "-gripper.wkt"), k, dir, tag);
    ASSERT_EQ(run.r.exit_code, 0) << run.r.output;
    EXPECT_NEAR(run.eps / k, base.eps, 1e-9 * base.eps);
    expect_scaled_cages(base, run, k, 1e-6, 1e-5);
  }
}

// The defaults only (issue 31): u_t is relative to the scene (0.04 rho F), as eps and the theta
// scale are, so a scene in metres, microns or kilometres gives the same cages, each energy
// and position k times the unit scene's (relative 1e-9), and summary.json records k times
// the unit scene's u_t. The cup and obj1 in the parallel jaw (whose best cage, 7.9, was
// pruned by the absolute 0.5 of earlier versions once the scene was given in metres).
RunResult run_defaults(const std::string& part, const std::string& gripper, int64_t samples,
                       const std::string& out) {
  return run_synthesize(part, gripper, out, "-n " + std::to_string(samples));
}

void check_defaults_scale_free(const std::string& part, const std::string& gripper,
                               int64_t samples) {
  const test::TempDir dir;
  const RunResult base = run_defaults(part, gripper, samples, dir.file("unit"));
  ASSERT_EQ(base.r.exit_code, 0) << base.r.output;
  ASSERT_FALSE(base.cages.empty()) << base.r.output;
  ASSERT_GT(base.u_t, 0);
  for (double k : {1e-6, 1e-3, 1e3, 1e6}) {
    SCOPED_TRACE("scale " + std::to_string(k));
    const std::string tag = "k" + std::to_string(int(std::lround(std::log10(k))));
    const RunResult run =
        run_defaults(scaled_copy(part, k, dir, tag + "-part.wkt"),
                     scaled_copy(gripper, k, dir, tag + "-gripper.wkt"), samples, dir.file(tag));
    ASSERT_EQ(run.r.exit_code, 0) << run.r.output;
    EXPECT_NEAR(run.u_t / k, base.u_t, 1e-9 * base.u_t);
    expect_scaled_cages(base, run, k, 1e-9, 1e-6);  // theta: %.10g of ~300 degrees
  }
}

TEST(ScaleInvariance, DefaultsAreScaleFreeCup) {
  check_defaults_scale_free(test::data_path("scenes/cup/part.wkt"),
                            test::data_path("scenes/cup/gripper.wkt"), 3000);
}

TEST(ScaleInvariance, DefaultsAreScaleFreeObj1InTheJaw) {
  check_defaults_scale_free(test::data_path("parts/obj1.wkt"),
                            test::data_path("grippers/parallel_jaw_fig5.wkt"), 10000);
}

TEST(ScaleInvariance, TinyPartInANormalCupEndsQuickly) {
  const test::TempDir dir;
  const std::string part = scaled_copy(test::data_path("scenes/cup/part.wkt"), 1e-9, dir, "p.wkt");
  const std::string gripper = test::data_path("scenes/cup/gripper.wkt");
  // Default theta scale (about rho, so a period ~1e-8 against samples ~1e-3 apart): no
  // periodic triangulation exists at this density, and the run must say so, not hang.
  const RunResult dflt = synthesize(part, gripper, 1, dir, "default");
  ASSERT_NE(dflt.r.exit_code, 124) << "timed out";
  if (dflt.r.exit_code != 0) {
    EXPECT_NE(dflt.r.output.find("--theta-scale"), std::string::npos) << dflt.r.output;
  }
  // With a theta period comparable to the sample spacing it goes through; the balls are
  // 1e-9 thin, so no cage is expected, only a finished run.
  const RunResult wide = synthesize(part, gripper, 1, dir, "wide", "--theta-scale 0.3");
  EXPECT_EQ(wide.r.exit_code, 0) << wide.r.output;
  EXPECT_GT(wide.eps, 0);
  EXPECT_LT(wide.eps, 1e-9);  // relative to the part (1e-6 rho) and the scene's rounding
}

}  // namespace
}  // namespace ebcs
