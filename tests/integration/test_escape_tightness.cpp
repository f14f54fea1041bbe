// Escape carving's limits where they bind: a refined run (Release; 50,000 samples).
//
// obj7 in the Zymark at 50,000 samples (seed 1, the default three refinement rounds): the
// refined complex is dense near the passages, and the ways in from where the bottleneck search
// ends back to the cage (common/cages/escape_carving.h) number more than a hundred before the
// first restart. Measured: 6.4665 with the default (up to 1024 ways in), 0.951 of the grid
// reference 6.80 (data/reference-energies.csv); 6.2390 (0.917) with up to 64, the old limit.
#include <gtest/gtest.h>

#include "common/collision/scene_checker.h"
#include "common/cages/escape_carving.h"
#include "common/io/complex_file.h"
#include "common/io/embedded_geometry.h"
#include "common/persistence/filtration.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/persistence/persistence_stage.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

TEST(EscapeTightness, Obj7ZymarkRefinedCutsMoreThanSixtyFourWaysIn) {
  test::TempDir dir;
  SynthesizeOptions o;
  o.part_file = test::data_path("parts/obj7.wkt");
  o.gripper_file = test::data_path("grippers/zymark_fig5.wkt");
  o.out_dir = dir.path();
  o.samples = 50000;
  o.seed = 1;
  const SynthesizeResult r = run_synthesis(o);
  ASSERT_EQ(r.cages.directions.size(), 1u);
  ASSERT_FALSE(r.cages.directions[0].cages.empty());
  const double best = r.cages.directions[0].cages[0].escape_energy;
  constexpr double kReference = 6.80;
  EXPECT_GT(best, 0.94 * kReference) << "obj7 at 50k fell back below 0.94 of the reference";

  // The same complex and filtration, carved with the old limit of 64 ways in.
  const ComplexFile cf = read_complex(dir.file("complex.h5"));
  const auto checker = make_scene_checker(cf.geometry, complex_depth_backend(cf));
  Filtration few_ways = make_filtration(cf.complex, 90, 1.0);
  CarveOptions few;
  few.ways_in_per_restart = 64;
  carve_escape_passages(cf.complex, few_ways, *checker, complex_radius_rule(cf), few);
  PersistenceStageOptions po;
  po.min_energy = 0;
  const DirectionCages d = run_persistence_direction(cf, few_ways, *checker, po);
  ASSERT_FALSE(d.cages.empty());
  EXPECT_LT(d.cages[0].escape_energy, 0.97 * best)
      << "64 ways in are enough here now: the test no longer shows the limit binding";
}

}  // namespace
}  // namespace ebcs
