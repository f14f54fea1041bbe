// Tampered numbers in stage files, through the executables (issue 14): a stage file that is
// complete and checksummed but holds a NaN pose, a negative radius, a position off the
// period or an order that is not the filtration order is refused by the stage that reads it
// with exit 3 (never a signal), the message naming the file and the dataset; the refused
// stage writes nothing, and an earlier file at its output stays as it was. ebcs-synthesize
// rerun into a folder with such a file refuses it the same way and leaves the folder alone.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/io/samples_file.h"
#include "common/util/sha256.h"
#include "support/h5_rewrite.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string bin(const std::string& exe) { return test::bin_path(exe) + " -q "; }
std::string scene(const std::string& f) { return test::data_path("scenes/cup/" + f); }
std::string synthesize(const std::string& out) {
  return bin("ebcs-synthesize") + "-p " + scene("part.wkt") + " -g " + scene("gripper.wkt") +
         " -n 2000 -o " + out;
}

// Writes `to`: `from` with element `index` of dataset `name` set to v.
void tamper(const std::string& from, const std::string& to, const char* format, int64_t version,
            const std::string& name, size_t index, double v) {
  test::rewrite_h5(from, to, format, version, [&](const std::string& n, test::NumericData& d) {
    if (n != name) return;
    if (d.is_real)
      d.real.at(index) = v;
    else
      d.integer.at(index) = int64_t(v);
  });
}

// Every file of a folder and the SHA-256 of its bytes (temporary files included: a refused
// stage must leave none). Not the run folder's lock, which names the process that held it.
std::map<std::string, std::string> folder(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".ebcs.lock")
      files[e.path().filename().string()] = sha256_file_hex(e.path().string());
  return files;
}

// `command` (whose output is `out`, already holding an earlier file) exits with exactly 3,
// naming `file` and `dataset`, and leaves `out`'s folder as it was.
void expect_refused(const std::string& command, const std::string& file, const std::string& dataset,
                    const std::string& out) {
  SCOPED_TRACE(command);
  const auto before = folder(fs::path(out).parent_path().string());
  const auto r = test::run_command(command);
  EXPECT_EQ(r.exit_code, 3) << r.output;  // 128 + n: killed by signal n
  EXPECT_NE(r.output.find(file + ": dataset '" + dataset + "'"), std::string::npos)
      << "no '" << file << ": dataset '" << dataset << "'' in: " << r.output;
  EXPECT_EQ(folder(fs::path(out).parent_path().string()), before)
      << "the refused command changed its output folder";
}

TEST(ValueRefusals, StagesExit3NamingTheFileAndDataset) {
  test::TempDir dir;
  const std::string run = dir.file("run");
  auto r = test::run_command(synthesize(run));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string samples = run + "/samples.h5", complex = run + "/complex.h5",
                    filtration = run + "/filtration-0.h5";
  const std::string work = dir.file("work"), out = work + "/out.h5";
  fs::create_directories(work);
  test::write_file(out, "an earlier output, kept\n");

  // Samples into ebcs-triangulate (NaN poses crashed it in OmittedCopies, NaN or infinite
  // radii in GMP; the others were taken).
  const std::string bad = work + "/bad.h5";
  struct Case {
    std::string dataset;
    size_t index;
    double value;
  };
  for (const Case& c : {Case{"poses", 30, kNaN}, Case{"poses", 31, kInf}, Case{"poses", 32, kNaN},
                        Case{"poses", 5, 1e6}, Case{"poses", 8, -0.25}, Case{"radius", 17, kNaN},
                        Case{"radius", 17, kInf}, Case{"radius", 17, -0.5}, Case{"depth", 3, kNaN},
                        Case{"attempt", 4, -1}}) {
    tamper(samples, bad, kSamplesFormat, kSamplesFormatVersion, c.dataset, c.index, c.value);
    expect_refused(bin("ebcs-triangulate") + bad + " -o " + out, bad, c.dataset, out);
  }
  // Complexes into ebcs-filtration and ebcs-persistence.
  for (const Case& c : {Case{"vertices/position", 4, kNaN}, Case{"vertices/position", 5, 1e9},
                        Case{"vertices/radius", 6, -1}, Case{"edges/vertices", 0, 1e9}}) {
    tamper(complex, bad, kComplexFormat, kComplexFormatVersion, c.dataset, c.index, c.value);
    expect_refused(bin("ebcs-filtration") + bad + " -o " + out, bad, c.dataset, out);
    expect_refused(bin("ebcs-persistence") + bad + " " + filtration + " -o " + out, bad, c.dataset,
                   out);
  }
  // Filtrations into ebcs-persistence: a NaN value; the order with two entries swapped (it
  // was taken).
  tamper(filtration, bad, kFiltrationFormat, kFiltrationFormatVersion,
         "directions/0/triangle_value", 7, kNaN);
  expect_refused(bin("ebcs-persistence") + complex + " " + bad + " -o " + out, bad,
                 "directions/0/triangle_value", out);
  test::rewrite_h5(filtration, bad, kFiltrationFormat, kFiltrationFormatVersion,
                   [](const std::string& n, test::NumericData& d) {
                     if (n == "directions/0/order") std::swap(d.integer.at(40), d.integer.at(900));
                   });
  expect_refused(bin("ebcs-persistence") + complex + " " + bad + " -o " + out, bad,
                 "directions/0/order", out);
}

TEST(ValueRefusals, SynthesizeRerunRefusesATamperedFileAndKeepsTheFolder) {
  test::TempDir dir;
  const std::string run = dir.file("run");
  auto r = test::run_command(synthesize(run));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string copy = dir.file("copy.h5");
  // A NaN pose in samples.h5 (a rerun reused it and crashed in the triangulation).
  tamper(run + "/samples.h5", copy, kSamplesFormat, kSamplesFormatVersion, "poses", 9, kNaN);
  fs::copy_file(copy, run + "/samples.h5", fs::copy_options::overwrite_existing);
  expect_refused(synthesize(run), run + "/samples.h5", "poses", run + "/samples.h5");
  // A fresh run; then an infinite cage pose in cages-0.h5.
  r = test::run_command(synthesize(run) + " --force");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  tamper(run + "/cages-0.h5", copy, kCagesFormat, kCagesFormatVersion, "directions/0/cages/pose", 0,
         kInf);
  fs::copy_file(copy, run + "/cages-0.h5", fs::copy_options::overwrite_existing);
  expect_refused(synthesize(run), run + "/cages-0.h5", "directions/0/cages/pose",
                 run + "/cages-0.h5");
  // --force redoes everything, tampered or not.
  r = test::run_command(synthesize(run) + " --force");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

// A rerun reads the complex's arrays only when a direction must be computed: reusing every
// direction it reads the header (a sweep's cell summary reads a few kB, not the whole
// complex); once a direction needs them, the arrays are read and checked, and a tampered
// complex is refused like any other stage file.
TEST(ValueRefusals, SynthesizeReadsTheComplexArraysOnlyWhenADirectionNeedsThem) {
  test::TempDir dir;
  const std::string run = dir.file("run");
  const std::string push = synthesize(run) + " --mode push --directions 2 --angle-limit 20";
  auto r = test::run_command(push);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string cages_csv = test::read_file(run + "/cages.csv");
  const std::string copy = dir.file("copy.h5");
  tamper(run + "/complex.h5", copy, kComplexFormat, kComplexFormatVersion, "vertices/position", 4,
         kNaN);
  fs::copy_file(copy, run + "/complex.h5", fs::copy_options::overwrite_existing);
  // Every direction reused: the arrays are not needed, so not read.
  r = test::run_command(push);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::read_file(run + "/cages.csv"), cages_csv);
  const std::string summary = test::read_file(run + "/summary.json");
  EXPECT_NE(summary.find("\"complex\": true"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"persistence\": true"), std::string::npos) << summary;
  // One direction to compute: now the arrays are read, and the NaN is refused.
  fs::remove(run + "/cages-1.h5");
  expect_refused(push, run + "/complex.h5", "vertices/position", run + "/complex.h5");
  // An untampered complex serves the recomputed direction: the same cages as at first.
  r = test::run_command(push + " --force");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::remove(run + "/cages-1.h5");
  r = test::run_command(push);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::read_file(run + "/cages.csv"), cages_csv);
}

}  // namespace
}  // namespace ebcs
