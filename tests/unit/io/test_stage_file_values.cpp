// Every number a stage file's reader reads is checked (issue 14): a small valid file of each
// kind (samples, complex, filtration, cages, verify) is copied with one dataset tampered
// (NaN, +-inf, negative, out of range, rows swapped), and the reader (for a filtration, the
// persistence stage, which also checks it against its complex) must throw InvalidValueError
// (an InputError: exit 3) naming the file, the dataset and the row, never crash. Every numeric
// dataset of every kind must have such a case, so a dataset added without checks fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/samples_file.h"
#include "common/io/stage_file.h"
#include "common/io/verify_file.h"
#include "common/lift/lift.h"
#include "common/sampling/refined_sampling.h"
#include "stages/filtration/filtration_stage.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"
#include "stages/triangulate/triangulate_stage.h"
#include "support/h5_rewrite.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

using test::NumericData;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// One tampering: `dataset` (its path in the file) is edited by `edit`; the reader must name it
// (and `row`, when >= 0).
struct Mutation {
  std::string dataset, label;
  std::function<void(NumericData&)> edit;
  int64_t row = -1;
};

size_t mid(const NumericData& d) { return d.rows() / 2; }

// Element (row, col) set to a value; row -1 = the middle row, so the message's row is known.
Mutation set_real(const std::string& ds, double v, size_t col = 0, int64_t row = -1) {
  Mutation m{ds, "set column " + std::to_string(col) + " to " + format_number(v), nullptr, row};
  m.edit = [v, col, row](NumericData& d) {
    d.real.at((row < 0 ? mid(d) : size_t(row)) * d.cols + col) = v;
  };
  return m;
}
Mutation set_int(const std::string& ds, int64_t v, size_t col = 0, int64_t row = -1) {
  Mutation m{ds, "set column " + std::to_string(col) + " to " + std::to_string(v), nullptr, row};
  m.edit = [v, col, row](NumericData& d) {
    d.integer.at((row < 0 ? mid(d) : size_t(row)) * d.cols + col) = v;
  };
  return m;
}
// Rows a and b exchanged (orders, sorted indices): no single value is wrong, the order is.
Mutation swap_rows(const std::string& ds, size_t a, size_t b) {
  Mutation m{ds, "swap rows " + std::to_string(a) + " and " + std::to_string(b), nullptr};
  m.edit = [a, b](NumericData& d) {
    for (size_t c = 0; c < d.cols; ++c) {
      if (d.is_real)
        std::swap(d.real.at(a * d.cols + c), d.real.at(b * d.cols + c));
      else
        std::swap(d.integer.at(a * d.cols + c), d.integer.at(b * d.cols + c));
    }
  };
  return m;
}
// Row `to` made a copy of row `from` (a duplicate where entries must differ).
Mutation copy_row(const std::string& ds, size_t from, size_t to) {
  Mutation m{ds, "copy row " + std::to_string(from) + " to " + std::to_string(to), nullptr};
  m.edit = [from, to](NumericData& d) {
    for (size_t c = 0; c < d.cols; ++c)
      d.integer.at(to * d.cols + c) = d.integer.at(from * d.cols + c);
  };
  return m;
}

// The usual attacks on a float dataset: NaN and +-inf where it must be finite.
void add_non_finite(std::vector<Mutation>& ms, const std::string& ds, size_t cols = 1) {
  for (size_t c = 0; c < cols; ++c)
    for (double v : {kNaN, kInf, -kInf}) ms.push_back(set_real(ds, v, c));
}

// Runs `read` on a copy of `valid` with mutation m applied; expects InvalidValueError naming
// the copy, the dataset and the row.
void expect_refused(const std::string& valid, const std::string& format, int64_t version,
                    const Mutation& m, const std::function<void(const std::string&)>& read) {
  SCOPED_TRACE(m.dataset + ": " + m.label);
  const std::string bad = valid + ".bad.h5";
  bool applied = false;
  test::rewrite_h5(valid, bad, format, version, [&](const std::string& name, NumericData& d) {
    if (name != m.dataset) return;
    m.edit(d);
    applied = true;
  });
  ASSERT_TRUE(applied) << "no dataset " << m.dataset;
  try {
    read(bad);
    ADD_FAILURE() << "accepted";
  } catch (const InvalidValueError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(bad + ": ", 0), 0u) << "does not start with the file: " << msg;
    EXPECT_NE(msg.find("'" + m.dataset + "'"), std::string::npos) << "no dataset in: " << msg;
    if (m.row >= 0) {
      EXPECT_NE(msg.find(" row " + std::to_string(m.row)), std::string::npos) << msg;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InvalidValueError: " << e.what();
  }
}

// Every mutation of `ms` is refused; the untouched copy is accepted; and every numeric
// dataset of the file has at least one mutation.
void check_kind(const std::string& valid, const std::string& format, int64_t version,
                std::vector<Mutation> ms, const std::function<void(const std::string&)>& read) {
  // Rows of each dataset, so that mutations can aim at the middle row and say so.
  std::map<std::string, size_t> rows;
  test::rewrite_h5(valid, valid + ".copy.h5", format, version,
                   [&](const std::string& name, NumericData& d) { rows[name] = d.rows(); });
  EXPECT_NO_THROW(read(valid + ".copy.h5")) << "the copier changed a valid file";
  std::set<std::string> covered;
  for (Mutation& m : ms) {
    if (!rows.count(m.dataset)) {
      ADD_FAILURE() << format << " has no dataset " << m.dataset;
      continue;
    }
    if (rows[m.dataset] == 0) continue;  // nothing to tamper with in this file
    if (m.row < 0 && m.label.rfind("set", 0) == 0) m.row = int64_t(rows[m.dataset] / 2);
    expect_refused(valid, format, version, m, read);
    covered.insert(m.dataset);
  }
  for (const auto& [name, n] : rows)
    if (n > 0) {
      EXPECT_TRUE(covered.count(name)) << format << ": no value check tested for " << name;
    }
}

// Small valid files of every kind, made once: the cup scene at 1000 samples (a cage).
class StageFileValues : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    SampleStageOptions so;
    so.part_file = test::data_path("scenes/cup/part.wkt");
    so.gripper_file = test::data_path("scenes/cup/gripper.wkt");
    so.samples = 1000;
    SampleSet samples = run_sample_stage(so);
    write_samples(file("samples.h5"), samples);
    complex_ = new ComplexFile(run_triangulate_stage(samples, TriangulateStageOptions()));
    write_complex(file("complex.h5"), *complex_);
    FiltrationStageOptions fo;
    write_filtration(file("filtration.h5"), run_filtration_stage(*complex_, fo));
    CagesFile cages = run_persistence_stage(*complex_, file("filtration.h5"), {});
    ASSERT_FALSE(cages.directions[0].cages.empty());
    // A second cage (another escape event), so that duplicates can be tried.
    Cage second = cages.directions[0].cages[0];
    second.escape_event += 1;
    cages.directions[0].cages.push_back(second);
    write_cages(file("cages.h5"), cages);

    VerifyFile v;
    v.tolerance = 1e-9;
    v.parameters = {{"planner", "lattice"}};
    VerifiedDirection d;
    d.cages_file = "cages.h5";
    for (int i = 0; i < 3; ++i) {
      VerifiedCage c;
      c.cage_index = i;
      c.pose = {0.5 * i, -1, 1.0 + i};
      c.potential = -1;
      c.escape_energy = 2;
      c.found = true;
      c.escape_level_upper = 1.5;
      c.escape_energy_upper = 2.5;
      c.seconds = 0.1;
      c.planner = "lattice";
      c.path = {c.pose, {c.pose.x, 3, c.pose.theta}, {c.pose.x, 9, c.pose.theta}};
      c.path_length = 10;
      d.cages.push_back(c);
    }
    v.directions.push_back(d);
    write_verify(file("verify.h5"), v);
  }
  static void TearDownTestSuite() {
    delete complex_;
    delete dir_;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }

  static test::TempDir* dir_;
  static ComplexFile* complex_;
};
test::TempDir* StageFileValues::dir_ = nullptr;
ComplexFile* StageFileValues::complex_ = nullptr;

TEST_F(StageFileValues, Samples) {
  std::vector<Mutation> ms;
  add_non_finite(ms, "poses", 3);
  for (double t : {-0.5, kTwoPi, 1e6}) ms.push_back(set_real("poses", t, 2));
  for (const char* ds : {"depth", "radius"}) {
    add_non_finite(ms, ds);
    ms.push_back(set_real(ds, -0.5));
  }
  ms.push_back(set_int("attempt", -1));
  ms.push_back(set_int("attempt", std::numeric_limits<int64_t>::max()));
  ms.push_back(swap_rows("attempt", 10, 11));
  // Adaptive refinement's round of each sample, in files that have it.
  const auto names =
      test::numeric_datasets(file("samples.h5"), kSamplesFormat, kSamplesFormatVersion);
  if (std::find(names.begin(), names.end(), "round") != names.end())
    ms.push_back(set_int("round", 99));
  check_kind(file("samples.h5"), kSamplesFormat, kSamplesFormatVersion, ms,
             [](const std::string& p) { read_samples(p); });
}

// A refined samples file (adaptive refinement: rounds and the refinement group): every value
// of those datasets is checked too.
TEST_F(StageFileValues, RefinedSamples) {
  SampleStageOptions so;
  so.part_file = test::data_path("scenes/cup/part.wkt");
  so.gripper_file = test::data_path("scenes/cup/gripper.wkt");
  so.samples = 600;
  SampleSet s = run_sample_stage(so);
  s.params.refine_rounds = 2;
  s.params.refine_first_fraction = 0.5;
  s.round.assign(s.size(), 0);
  const PartFrame part = make_part_frame(read_shape_file(so.part_file), std::nullopt);
  const PreparedShape gripper = prepare_shape(read_shape_file(so.gripper_file));
  const std::vector<RefinementTarget> targets = {
      {{s.x[0], s.y[0], s.params.theta_scale * s.theta[0]}, 1.0}};
  sample_near_targets(part, gripper, targets, 1, 300, 3000, s);
  sample_near_targets(part, gripper, {}, 2, 300, 0, s);
  s.refinement.samples_per_round = {600, 300, 300};
  s.refinement.attempts_per_round = {1000, 500, 500};
  s.refinement.targets_per_round = {1, 0};
  s.refinement.best_energy_per_round = {1.5, 2.5};
  s.params.samples = int64_t(s.size());
  const std::string path = file("refined-samples.h5");
  write_samples(path, s);
  EXPECT_EQ(read_samples(path).refinement.best_energy_per_round,
            s.refinement.best_energy_per_round);
  std::vector<Mutation> ms;
  add_non_finite(ms, "poses", 3);
  for (const char* ds : {"depth", "radius"}) add_non_finite(ms, ds);
  ms.push_back(set_int("attempt", -1));
  ms.push_back(set_int("round", 3));  // above refine_rounds
  ms.push_back(set_int("round", -1));
  ms.push_back(swap_rows("round", 599, 600));  // rounds never decrease
  for (const char* ds : {"refinement/samples_per_round", "refinement/attempts_per_round",
                         "refinement/targets_per_round"})
    ms.push_back(set_int(ds, -1));
  ms.push_back(set_real("refinement/best_energy_per_round", std::nan("")));
  check_kind(path, kSamplesFormat, kSamplesFormatVersion, ms,
             [](const std::string& p) { read_samples(p); });
}

TEST_F(StageFileValues, Complex) {
  std::vector<Mutation> ms;
  add_non_finite(ms, "vertices/position", 3);
  for (double z : {-0.5, 1e6}) ms.push_back(set_real("vertices/position", z, 2));
  add_non_finite(ms, "vertices/radius");
  ms.push_back(set_real("vertices/radius", -0.5));
  ms.push_back(set_int("vertices/sample_index", -2));
  ms.push_back(set_int("vertices/sample_index", 1 << 30));
  const std::map<std::string, int> cols = {{"edges", 2}, {"triangles", 3}, {"tetrahedra", 4}};
  for (const auto& [g, k] : cols) {
    for (int c = 0; c < k; ++c) {
      ms.push_back(set_int(g + "/vertices", -1, c));
      ms.push_back(set_int(g + "/vertices", 1 << 30, c));
    }
    ms.push_back(set_int(g + "/shift", 1, 0));  // the first vertex's shift is 0
    ms.push_back(set_int(g + "/in_alpha", 2));
  }
  ms.push_back(set_int("vertices/in_alpha", 2));
  for (int c = 0; c < 3; ++c) {
    ms.push_back(set_int("triangles/edges", -1, c));
    ms.push_back(set_int("triangles/edges", 1 << 30, c));
  }
  for (int c = 0; c < 2; ++c) {
    ms.push_back(set_int("triangles/cofaces", -2, c));
    ms.push_back(set_int("triangles/cofaces", 1 << 30, c));
  }
  for (int c = 0; c < 4; ++c) {
    ms.push_back(set_int("tetrahedra/triangles", -1, c));
    ms.push_back(set_int("tetrahedra/triangles", 1 << 30, c));
  }
  check_kind(file("complex.h5"), kComplexFormat, kComplexFormatVersion, ms,
             [](const std::string& p) { read_complex(p); });
}

// The header alone: what read_complex gives but the arrays, with the recorded row counts.
TEST_F(StageFileValues, ComplexHeader) {
  const ComplexFile whole = read_complex(file("complex.h5"));
  const ComplexFile head = read_complex_header(file("complex.h5"));
  EXPECT_TRUE(whole.arrays_read);
  EXPECT_FALSE(head.arrays_read);
  EXPECT_TRUE(head.complex.vertex_position.empty());
  EXPECT_TRUE(head.complex.tetrahedra.empty());
  const std::array<int64_t, 4> rows = {
      int64_t(complex_->complex.num_vertices()), int64_t(complex_->complex.num_edges()),
      int64_t(complex_->complex.num_triangles()), int64_t(complex_->complex.num_tetrahedra())};
  EXPECT_EQ(complex_rows(whole), rows);
  EXPECT_EQ(complex_rows(head), rows);
  EXPECT_EQ(complex_rows(*complex_), rows);
  EXPECT_EQ(complex_content_sha256(head), complex_content_sha256(whole));
  EXPECT_EQ(head.parameters, whole.parameters);
  EXPECT_EQ(head.geometry.part_wkt, whole.geometry.part_wkt);
  EXPECT_EQ(head.complex.theta_scale, whole.complex.theta_scale);
  EXPECT_EQ(head.hidden_samples, whole.hidden_samples);
  EXPECT_EQ(head.ebcs_version, whole.ebcs_version);
  // A tampered array is for the full reader to find: the header reader does not look.
  const std::string bad = file("complex-count.h5");
  test::rewrite_h5(file("complex.h5"), bad, kComplexFormat, kComplexFormatVersion,
                   [](const std::string& n, test::NumericData& d) {
                     if (n == "vertices/radius") d.real.at(3) = -1;
                   });
  EXPECT_NO_THROW(read_complex_header(bad));
  EXPECT_THROW(read_complex(bad), InvalidValueError);
}

TEST_F(StageFileValues, Filtration) {
  std::vector<Mutation> ms;
  const std::string d = "directions/0/";
  for (const char* v : {"vertex_value", "edge_value", "triangle_value", "tetrahedron_value"}) {
    ms.push_back(set_real(d + v, kNaN));
    ms.push_back(set_real(d + v, -kInf));
  }
  // The order: entries that are no simplex, duplicates, and neighbours swapped (values out
  // of order, or equal values out of id order).
  ms.push_back(set_int(d + "order", -1));
  ms.push_back(set_int(d + "order", SimplexId::make(4, 0)));
  ms.push_back(set_int(d + "order", SimplexId::make(1, 1 << 30)));
  ms.push_back(copy_row(d + "order", 100, 101));
  const FiltrationFile whole = read_filtration(file("filtration.h5"));
  const Filtration& f = whole.directions[0];
  size_t tie = 0, drop = 0;  // a pair of neighbours with equal and with different values
  auto value = [&](int64_t id) { return f.value[SimplexId::dim(id)][SimplexId::index(id)]; };
  for (size_t p = 1; p < f.order.size() && (!tie || !drop); ++p)
    (value(f.order[p - 1]) == value(f.order[p]) ? tie : drop) = p;
  ASSERT_GT(tie, 0u);
  ASSERT_GT(drop, 0u);
  ms.push_back(swap_rows(d + "order", tie - 1, tie));
  ms.push_back(swap_rows(d + "order", drop - 1, drop));
  ms.push_back(set_real("angles_deg", 45));
  ms.push_back(set_real("angles_deg", kNaN));
  // Read through the persistence stage: the reader, then the checks against the complex.
  const ComplexFile& c = *complex_;
  check_kind(file("filtration.h5"), kFiltrationFormat, kFiltrationFormatVersion, ms,
             [&](const std::string& p) { run_persistence_stage(c, p, {}); });
}

// What only the complex can tell: as many values as simplices, +inf in A (and finite outside
// it, but for wholly covered edges and triangles and closed pockets), faces first.
TEST_F(StageFileValues, FiltrationAgainstItsComplex) {
  const std::string path = file("filtration.h5");
  const Complex& c = complex_->complex;
  const Filtration f = read_filtration(path).directions[0];
  auto expect_refused = [&](const Filtration& bad, const std::string& dataset) {
    try {
      check_filtration_matches(path, 0, bad, c);
      ADD_FAILURE() << "accepted a bad " << dataset;
    } catch (const InvalidValueError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": dataset 'directions/0/" + dataset + "'"),
                std::string::npos)
          << e.what();
    }
  };
  EXPECT_NO_THROW(check_filtration_matches(path, 0, f, c));
  Filtration fewer = f;
  fewer.value[3].pop_back();
  expect_refused(fewer, "tetrahedron_value");
  // A tetrahedron outside A with +inf and a finite triangle, one inside with a finite value.
  // (An edge or triangle outside A may be +inf: its balls cover it whole; so may a pocket, a
  // tetrahedron whose triangles are all +inf, certified_walls.h.)
  auto has_finite_triangle = [&](size_t t) {
    for (const int32_t tri : c.tetrahedron_triangles[t])
      if (f.value[2][size_t(tri)] != kInf) return true;
    return false;
  };
  for (size_t i = 0; i < c.num_tetrahedra(); ++i)
    if (!c.tetrahedron_in_alpha[i] && has_finite_triangle(i)) {
      Filtration inf = f;
      inf.value[3][i] = kInf;
      expect_refused(inf, "tetrahedron_value");
      Filtration pocket = inf;  // the same with its triangles +inf
      for (const int32_t tri : c.tetrahedron_triangles[i]) pocket.value[2][size_t(tri)] = kInf;
      EXPECT_NO_THROW(check_filtration_matches(path, 0, pocket, c));
      break;
    }
  for (size_t i = 0; i < c.num_edges(); ++i)
    if (!c.edge_in_alpha[i]) {
      Filtration covered = f;
      covered.value[1][i] = kInf;
      EXPECT_NO_THROW(check_filtration_matches(path, 0, covered, c));
      break;
    }
  for (size_t i = 0; i < c.num_tetrahedra(); ++i)
    if (c.tetrahedron_in_alpha[i]) {
      Filtration fin = f;
      fin.value[3][i] = 0;
      expect_refused(fin, "tetrahedron_value");
      break;
    }
  // A vertex moved to the very end, after its edges, with a value that keeps the order
  // sorted: the reader's checks pass, faces-before-cofaces does not.
  Filtration late = f;
  double lowest = kInf;
  for (const auto& v : f.value)
    for (double x : v) lowest = std::min(lowest, x);
  size_t v = 0;
  while (c.vertex_in_alpha.at(v)) ++v;  // outside A, so a finite value is right for it
  late.value[0][v] = lowest - 1;
  const auto at = std::find(late.order.begin(), late.order.end(), SimplexId::make(0, int64_t(v)));
  ASSERT_NE(at, late.order.end());
  late.order.erase(at);
  late.order.push_back(SimplexId::make(0, int64_t(v)));
  expect_refused(late, "order");
}

TEST_F(StageFileValues, Cages) {
  std::vector<Mutation> ms;
  const std::string d = "directions/0/diagram/", c = "directions/0/cages/";
  ms.push_back(set_int(d + "birth_triangle", -1));
  ms.push_back(swap_rows(d + "birth_triangle", 0, 1));
  ms.push_back(set_int(d + "death_tetrahedron", -1));
  ms.push_back(set_real(d + "birth", kNaN));
  ms.push_back(set_real(d + "birth", -kInf));
  add_non_finite(ms, d + "death");
  ms.push_back(set_int(d + "status", 1));  // zero persistence: never a row
  ms.push_back(set_int(d + "status", 9));
  add_non_finite(ms, c + "pose", 3);
  for (double t : {-0.5, 7.0}) ms.push_back(set_real(c + "pose", t, 2));
  add_non_finite(ms, c + "potential");
  for (const char* ds : {"escape_level", "paper_energy"}) {
    ms.push_back(set_real(c + ds, kNaN));
    ms.push_back(set_real(c + ds, -kInf));
  }
  ms.push_back(set_real(c + "escape_energy", kNaN));
  ms.push_back(set_real(c + "escape_energy", -1));
  add_non_finite(ms, c + "void_volume");
  ms.push_back(set_real(c + "void_volume", -1));
  ms.push_back(set_int(c + "void_tetrahedra", -1));
  ms.push_back(set_int(c + "pair", -1));
  ms.push_back(set_int(c + "pair", 1 << 30));
  ms.push_back(set_int(c + "tetrahedron", -1));
  ms.push_back(copy_row(c + "escape_event", 0, 1));     // one cage per escape event
  ms.push_back(set_int(c + "escape_event", -5, 0, 0));  // a finite escape level: a triangle
  ms.push_back(set_int(c + "reachable", 2));
  check_kind(file("cages.h5"), kCagesFormat, kCagesFormatVersion, ms,
             [](const std::string& p) { read_cages(p); });
}

TEST_F(StageFileValues, Verify) {
  std::vector<Mutation> ms;
  const std::string c = "directions/0/cages/", p = "directions/0/paths/";
  ms.push_back(set_int(c + "cage_index", -1));
  add_non_finite(ms, c + "pose", 3);
  ms.push_back(set_real(c + "pose", 7.0, 2));
  add_non_finite(ms, c + "potential");
  ms.push_back(set_real(c + "escape_energy", kNaN));
  ms.push_back(set_real(c + "escape_energy", -1));
  ms.push_back(set_int(c + "found", 2));
  ms.push_back(set_int(c + "broken", 2));
  for (const char* ds : {"escape_level_upper", "escape_energy_upper"}) {
    ms.push_back(set_real(c + ds, kNaN));
    ms.push_back(set_real(c + ds, -kInf));
  }
  for (const char* ds : {"seconds", "path_length"}) {
    add_non_finite(ms, c + ds);
    ms.push_back(set_real(c + ds, -1));
  }
  ms.push_back(set_int(p + "offset", 1, 0, 0));
  ms.push_back(swap_rows(p + "offset", 1, 2));
  add_non_finite(ms, p + "poses", 3);
  check_kind(file("verify.h5"), kVerifyFormat, kVerifyFormatVersion, ms,
             [](const std::string& path) { read_verify(path); });
}

}  // namespace
}  // namespace ebcs
