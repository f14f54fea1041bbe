// Each record's field table (common/util/field_table.h) against everything that writes or reads
// the record: the cages and verify files hold exactly the table's fields as datasets, of the
// table's shapes, and read back equal; each reader refuses a value against its field's rule,
// naming the field; cages.csv, summary.json's cage entries and the printed table show exactly
// the reported fields, in the table's order. A field added to a record but not to its table
// (or to one writer only) fails here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "common/cages/cage_fields.h"
#include "common/io/cages_file.h"
#include "common/io/hdf5_file.h"
#include "common/io/stage_file.h"
#include "common/io/samples_file.h"
#include "common/io/verify_file.h"
#include "common/sampling/sample_columns.h"
#include "common/util/json_number.h"
#include "common/verify/verified_cage_fields.h"
#include "pipelines/synthesize/summary.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/sample/sample_stage.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool same(const Pose& a, const Pose& b) { return a.x == b.x && a.y == b.y && a.theta == b.theta; }
template <class T>
bool same(const T& a, const T& b) {
  return a == b;
}

// A value of type T that breaks `rule` (none where every value of the type obeys it).
template <class T>
std::optional<T> breaking(FieldRule rule) {
  if constexpr (std::is_same_v<T, Pose>) {
    if (rule == FieldRule::kPose) return Pose{0, 0, 7.0};  // theta outside [0, 2 pi)
  } else if constexpr (std::is_floating_point_v<T>) {
    switch (rule) {
      case FieldRule::kFinite: return kInf;
      case FieldRule::kFiniteOrInf: return -kInf;
      case FieldRule::kNonNegative:
      case FieldRule::kEnergy: return T(-1);
      default: break;
    }
  } else if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
    if (rule == FieldRule::kIndex) return T(-1);
  }
  return std::nullopt;
}

// Names and shapes of the datasets in `group` against the table: exactly its fields.
template <class Record, class Table>
void expect_columns(const std::string& file, const char* format, int64_t version,
                    const std::string& group, const Table& table, size_t rows) {
  h5::File f = h5::File::open(file, format, version);
  h5::Group g = f.open_group(group);
  std::vector<std::string> want;
  for_each_field(table, [&](const auto& field) {
    using T = std::decay_t<decltype(std::declval<Record>().*(field.member))>;
    want.push_back(field.name);
    const std::vector<uint64_t> shape = g.shape(field.name);
    ASSERT_FALSE(shape.empty()) << field.name;
    EXPECT_EQ(shape[0], rows) << field.name;
    if (ColumnTraits<T>::width > 1) {
      ASSERT_EQ(shape.size(), 2u) << field.name;
      EXPECT_EQ(shape[1], ColumnTraits<T>::width) << field.name;
    }
  });
  std::sort(want.begin(), want.end());
  EXPECT_EQ(g.child_names(), want) << "the datasets of " << group << " in " << file;
}

template <class Record, class Table>
void expect_equal_records(const Table& table, const Record& a, const Record& b) {
  for_each_field(table, [&](const auto& field) {
    EXPECT_TRUE(same(a.*(field.member), b.*(field.member))) << field.name;
  });
}

// For every field of `table` with a rule some value breaks: two rows from make_rows(), the
// second's field set to that value, written by write(file, rows) and read by read(file), which
// must refuse it naming the field. Returns how many fields were refused.
template <class Record, class Table, class Make, class Write, class Read>
int refused_fields(const Table& table, Make make_rows, Write write, Read read) {
  test::TempDir dir;
  int checked = 0;
  for_each_field(table, [&](const auto& field) {
    using T = std::decay_t<decltype(std::declval<Record>().*(field.member))>;
    const std::optional<T> bad = breaking<T>(field.rule);
    if (!bad) return;
    std::vector<Record> rows = make_rows();
    rows[1].*(field.member) = *bad;
    const std::string file = dir.file(std::string(field.name) + ".h5");
    write(file, rows);
    try {
      read(file);
      ADD_FAILURE() << field.name << ": a value against its rule was read";
    } catch (const InvalidValueError& e) {
      EXPECT_NE(std::string(e.what()).find("directions/0/cages/" + std::string(field.name)),
                std::string::npos)
          << e.what();
      ++checked;
    }
  });
  return checked;
}

Cage sample_cage(int i) {
  Cage c;
  c.pair = i;
  c.tetrahedron = 10 + i;
  c.escape_event = 100 + i;
  c.pose = {1.5 + i, -2.25, 0.75};
  c.potential = -3.5 + i;
  c.escape_level = 4.0 + i;
  c.escape_energy = 7.5 + i;
  c.paper_energy = 7.0 + i;
  c.void_tetrahedra = 33 + i;
  c.void_volume = 0.125 * (i + 1);
  c.reachable = i % 2 == 0;
  return c;
}

CagesFile cages_file_with(const std::vector<Cage>& cages) {
  CagesFile cf;
  cf.filtration_content_sha256 = std::string(64, 'b');
  DirectionCages d;
  for (size_t i = 0; i < cages.size(); ++i) {
    d.pairs.push_back({int32_t(i), int32_t(i), 10.0 + double(i), 1.0});
    d.status.push_back(PairStatus::kCage);
  }
  d.cages = cages;
  cf.directions.push_back(d);
  return cf;
}

TEST(FieldTables, CagesFileHoldsExactlyTheTableAndReadsItBack) {
  test::TempDir dir;
  const CagesFile cf = cages_file_with({sample_cage(0), sample_cage(1), sample_cage(2)});
  write_cages(dir.file("c.h5"), cf);
  expect_columns<Cage>(dir.file("c.h5"), kCagesFormat, kCagesFormatVersion, "directions/0/cages", cage_fields(), 3);
  const CagesFile back = read_cages(dir.file("c.h5"));
  ASSERT_EQ(back.directions.at(0).cages.size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    expect_equal_records(cage_fields(), cf.directions[0].cages[i], back.directions[0].cages[i]);
}

TEST(FieldTables, CagesReaderRefusesEachFieldAgainstItsRule) {
  const int checked = refused_fields<Cage>(
      cage_fields(), [] { return std::vector<Cage>{sample_cage(0), sample_cage(1)}; },
      [](const std::string& f, const std::vector<Cage>& rows) {
        write_cages(f, cages_file_with(rows));
      },
      [](const std::string& f) { read_cages(f); });
  EXPECT_GE(checked, 8);  // every field with a refusable rule
}

VerifiedCage sample_verified(int i, bool found) {
  VerifiedCage c;
  c.cage_index = i;
  c.pose = {0.5, 1.5 + i, 2.0};
  c.potential = -1.0 + i;
  c.escape_energy = 3.0 + i;
  c.found = found;
  c.escape_level_upper = found ? 2.5 + i : kInf;
  c.escape_energy_upper = found ? 3.5 : kInf;
  c.broken = false;
  c.seconds = 0.25;
  c.planner = i % 2 ? "lattice" : "rrtconnect";
  if (found) c.path = {c.pose, {9, 9, 9}};
  c.path_length = found ? 12.5 : 0;
  return c;
}

VerifyFile verify_file_with(const std::vector<VerifiedCage>& cages) {
  VerifyFile v;
  v.tolerance = 1e-9;
  VerifiedDirection d;
  d.cages_file = "cages-0.h5";
  d.cages = cages;
  v.directions.push_back(d);
  return v;
}

TEST(FieldTables, VerifyFileHoldsExactlyTheTableAndReadsItBack) {
  test::TempDir dir;
  const VerifyFile v = verify_file_with({sample_verified(0, true), sample_verified(1, false)});
  write_verify(dir.file("v.h5"), v);
  expect_columns<VerifiedCage>(dir.file("v.h5"), kVerifyFormat, kVerifyFormatVersion,
                               "directions/0/cages", verified_cage_fields(), 2);
  const VerifyFile back = read_verify(dir.file("v.h5"));
  ASSERT_EQ(back.directions.at(0).cages.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    expect_equal_records(verified_cage_fields(), v.directions[0].cages[i],
                         back.directions[0].cages[i]);
    EXPECT_EQ(back.directions[0].cages[i].path.size(), v.directions[0].cages[i].path.size());
  }
}

TEST(FieldTables, VerifyReaderRefusesEachFieldAgainstItsRule) {
  const int checked = refused_fields<VerifiedCage>(
      verified_cage_fields(),
      [] { return std::vector<VerifiedCage>{sample_verified(0, true), sample_verified(1, true)}; },
      [](const std::string& f, const std::vector<VerifiedCage>& rows) {
        write_verify(f, verify_file_with(rows));
      },
      [](const std::string& f) { read_verify(f); });
  EXPECT_GE(checked, 7);
}

// The samples' columns (common/sampling/sample_columns.h): the file's datasets at its root are
// exactly the table's, each with one row per sample, and read back equal; a column against its
// rule is refused by name; the content hash covers the hashed columns and no other.
TEST(FieldTables, SamplesFileHoldsExactlyTheColumnTable) {
  test::TempDir dir;
  SampleStageOptions so;
  so.part_file = test::data_path("scenes/cup/part.wkt");
  so.gripper_file = test::data_path("scenes/cup/gripper.wkt");
  so.samples = 500;
  so.quiet = true;
  SampleSet s = run_sample_stage(so);
  write_samples(dir.file("s.h5"), s);
  std::vector<std::string> want;
  {
    h5::File f = h5::File::open(dir.file("s.h5"), kSamplesFormat, kSamplesFormatVersion);
    for_each_field(sample_columns(), [&](const auto& c) {
      want.push_back(c.name);
      const std::vector<uint64_t> shape = f.shape(c.name);
      ASSERT_FALSE(shape.empty()) << c.name;
      EXPECT_EQ(shape[0], s.size()) << c.name;
    });
    std::vector<std::string> datasets;
    for (const std::string& name : f.child_names()) {
      try {
        f.shape(name);
        datasets.push_back(name);
      } catch (const std::exception&) {  // a group (geometry, parameters, ...), not a column
      }
    }
    std::sort(want.begin(), want.end());
    EXPECT_EQ(datasets, want) << "the samples file's root datasets";
  }
  const SampleSet back = read_samples(dir.file("s.h5"));
  EXPECT_EQ(back.x, s.x);
  EXPECT_EQ(back.theta, s.theta);
  EXPECT_EQ(back.depth, s.depth);
  EXPECT_EQ(back.radius, s.radius);
  EXPECT_EQ(back.attempt, s.attempt);
  EXPECT_EQ(samples_content_sha256(back), samples_content_sha256(s));

  SampleSet bad = s;
  bad.radius[3] = -1;
  write_samples(dir.file("bad.h5"), bad);
  try {
    read_samples(dir.file("bad.h5"));
    ADD_FAILURE() << "a negative radius was read";
  } catch (const InvalidValueError& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
  // Hashed columns change the hash; the others (attempt, round) do not.
  SampleSet other = s;
  other.depth[0] += 1e-9;
  EXPECT_NE(samples_content_sha256(other), samples_content_sha256(s));
  other = s;
  other.round.assign(s.size(), 1);
  EXPECT_EQ(samples_content_sha256(other), samples_content_sha256(s));
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string item; std::getline(s, item, sep);) out.push_back(item);
  return out;
}

TEST(FieldTables, ReportsShowExactlyTheReportedFieldsInTableOrder) {
  SynthesizeResult res;
  res.cages = cages_file_with({sample_cage(0), sample_cage(1)});
  res.cages.directions[0].cages[1].escape_energy = kInf;
  res.ranking = {0};
  const std::vector<std::string> reported = report_column_names<Cage>(cage_fields());
  EXPECT_EQ(reported, (std::vector<std::string>{"x", "y", "theta_deg", "escape_energy",
                                                "paper_energy", "void_tetrahedra", "void_volume",
                                                "potential", "reachable"}))
      << "cages.csv's columns are an interface (docs/formats.md): add, never rename";

  // cages.csv: the rank columns, then the reported fields; each value as the field holds it.
  const std::vector<std::string> lines = split(cages_csv(res), '\n');
  ASSERT_EQ(lines.size(), 3u);
  std::vector<std::string> want = {"direction_rank", "angle_deg", "cage_rank"};
  want.insert(want.end(), reported.begin(), reported.end());
  EXPECT_EQ(split(lines[0], ','), want);
  for (size_t i = 0; i < 2; ++i) {
    const std::vector<std::string> row = split(lines[1 + i], ',');
    ASSERT_EQ(row.size(), want.size());
    const Cage& c = res.cages.directions[0].cages[i];
    EXPECT_EQ(row[3], number_text(c.pose.x));
    EXPECT_EQ(row[5], number_text(degrees(c.pose.theta)));
    EXPECT_EQ(row[6], number_text(c.escape_energy));
    EXPECT_EQ(row[11], c.reachable ? "1" : "0");
  }

  // summary.json's cage entries: the same names in the same order.
  Json j = Json::object();
  report_fields(cage_fields(), sample_cage(0), JsonSink{j});
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, reported);

  // The printed table: every table column's header, in order, and a row per cage.
  const std::string table = cage_table(res, 10);
  std::vector<std::string> headers;
  report_fields(cage_fields(), Cage{}, [&](const char*, const TableColumn& c, const auto&) {
    if (c.header) headers.push_back(c.header);
  });
  const std::vector<std::string> table_lines = split(table, '\n');
  ASSERT_EQ(table_lines.size(), 3u);
  size_t at = 0;
  for (const std::string& h : headers) {
    const size_t found = table_lines[0].find(h, at);
    ASSERT_NE(found, std::string::npos) << h << " in " << table_lines[0];
    at = found + h.size();
  }
  EXPECT_NE(table_lines[1].find("yes"), std::string::npos);  // reachable, a flag as yes / no
}

}  // namespace
}  // namespace ebcs
