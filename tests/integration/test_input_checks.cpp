// The input side of issue 14: a part written clockwise is the same part (same hash, samples and
// cages); a UTF-8 byte order mark is ignored; a folder or a FIFO given as an input is refused at
// once with a message that says what it is (never read, so never waited on); --threads is capped
// at the cores the process may use; a run too large for the memory is refused before anything
// is written (or, under --force, warned about); every stage prints its progress.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/stat.h>
#include <tbb/info.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "common/geometry/shape_io.h"
#include "common/io/samples_file.h"
#include "common/util/errors.h"
#include "common/util/resources.h"
#include "pipelines/synthesize/memory_model.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

namespace fs = std::filesystem;

std::string q(const std::string& s) { return "'" + s + "'"; }
std::string bin(const std::string& exe) { return q(test::bin_path(exe)); }
std::string part() { return test::data_path("parts/obj1.wkt"); }
std::string jaw() { return test::data_path("grippers/parallel_jaw_fig5.wkt"); }

// Commands run under timeout(1): a command that blocks (a FIFO opened for reading) fails the
// test with exit 124 instead of hanging it. A refusal takes milliseconds, so those get a short
// limit (the suite stays quick even where every one of them would block).
test::CommandResult run(const std::string& command, int seconds = 120) {
  return test::run_command("timeout " + std::to_string(seconds) + " " + command);
}

// Every ring's coordinate list reversed, as a person (or a CAD export) writes the same polygon
// clockwise.
std::string reverse_rings(const std::string& wkt) {
  std::string out;
  size_t pos = 0;
  const std::regex ring("\\(([^()]+)\\)");
  for (std::sregex_iterator it(wkt.begin(), wkt.end(), ring), end; it != end; ++it) {
    out += wkt.substr(pos, size_t(it->position()) - pos);
    std::vector<std::string> points;
    std::string list = (*it)[1].str(), point;
    for (size_t b = 0; b <= list.size();) {
      const size_t e = std::min(list.find(',', b), list.size());
      points.push_back(list.substr(b, e - b));
      b = e + 1;
    }
    std::reverse(points.begin(), points.end());
    out += "(";
    for (size_t i = 0; i < points.size(); ++i) out += (i ? "," : "") + points[i];
    out += ")";
    pos = size_t(it->position() + it->length());
  }
  return out + wkt.substr(pos);
}

nlohmann::json summary_of(const std::string& dir) {
  return nlohmann::json::parse(test::read_file(dir + "/summary.json"));
}

TEST(InputChecks, ClockwiseRingsAreTheSameShape) {
  // A square with a square hole, both rings the "wrong" way round, against the right way.
  const std::string ccw = "POLYGON((0 0, 4 0, 4 4, 0 4, 0 0), (1 1, 1 3, 3 3, 3 1, 1 1))";
  const std::string cw = reverse_rings(ccw);
  ASSERT_NE(cw, ccw);
  Shape a = parse_wkt(ccw, "ccw"), b = parse_wkt(cw, "cw");
  validate_and_orient(a, "ccw");
  validate_and_orient(b, "cw");
  EXPECT_EQ(to_wkt(a), to_wkt(b));
  EXPECT_EQ(prepare_shape(a).wkt, prepare_shape(b).wkt);
}

TEST(InputChecks, ClockwisePartAndGripperGiveTheSameRun) {
  test::TempDir dir;
  const std::string cw_part = dir.file("obj1-cw.wkt"), cw_jaw = dir.file("jaw-cw.wkt");
  test::write_file(cw_part, reverse_rings(test::read_file(part())));
  test::write_file(cw_jaw, reverse_rings(test::read_file(jaw())));
  ASSERT_NE(test::read_file(cw_part), test::read_file(part()));
  const std::string common = " -n 3000 --seed 7 -q";
  const auto a = run(bin("ebcs-synthesize") + " -p " + q(part()) + " -g " + q(jaw()) + " -o " +
                     q(dir.file("ccw")) + common);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run(bin("ebcs-synthesize") + " -p " + q(cw_part) + " -g " + q(cw_jaw) + " -o " +
                     q(dir.file("cw")) + common);
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const nlohmann::json sa = summary_of(dir.file("ccw")), sb = summary_of(dir.file("cw"));
  EXPECT_EQ(sa["parameters"]["part_sha256"], sb["parameters"]["part_sha256"]);
  EXPECT_EQ(sa["parameters"]["gripper_sha256"], sb["parameters"]["gripper_sha256"]);
  EXPECT_NE(sa["parameters"]["part_file_sha256"], sb["parameters"]["part_file_sha256"]);
  EXPECT_EQ(samples_content_sha256(read_samples(dir.file("ccw/samples.h5"))),
            samples_content_sha256(read_samples(dir.file("cw/samples.h5"))));
  EXPECT_EQ(sa["directions"], sb["directions"]);
  EXPECT_EQ(test::read_file(dir.file("ccw/cages.csv")), test::read_file(dir.file("cw/cages.csv")));
}

TEST(InputChecks, ByteOrderMarkIsIgnored) {
  test::TempDir dir;
  const std::string bom = "\xEF\xBB\xBF";
  // WKT, and a text mesh (OBJ), with and without the mark.
  const std::string wkt = test::read_file(part());
  test::write_file(dir.file("bom.wkt"), bom + wkt);
  EXPECT_EQ(to_wkt(read_shape_file(dir.file("bom.wkt"))), to_wkt(read_shape_file(part())));
  const std::string obj = "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  test::write_file(dir.file("plain.obj"), obj);
  test::write_file(dir.file("bom.obj"), bom + obj);
  EXPECT_EQ(to_wkt(read_shape_file(dir.file("bom.obj"))),
            to_wkt(read_shape_file(dir.file("plain.obj"))));
  const std::string off = "OFF\n4 2 0\n0 0 0\n2 0 0\n2 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n";
  test::write_file(dir.file("bom.off"), bom + off);
  EXPECT_EQ(to_wkt(read_shape_file(dir.file("bom.off"))),
            to_wkt(read_shape_file(dir.file("plain.obj"))));
  // A config file: its first key is read as written, not as "\xEF\xBB\xBFsamples".
  test::write_file(dir.file("run.toml"), bom + "samples = 700\nseed = 3\n");
  const auto r =
      run(bin("ebcs-sample") + " --config " + q(dir.file("run.toml")) + " -p " +
          q(dir.file("bom.wkt")) + " -g " + q(jaw()) + " -o " + q(dir.file("s.h5")) + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const SampleSet s = read_samples(dir.file("s.h5"));
  EXPECT_EQ(s.size(), 700u);
  EXPECT_EQ(s.params.seed, 3u);
}

// A folder and a FIFO in every input position: exit 3, the message, promptly (timeout(1) turns
// a blocked open into exit 124, which fails the exit code check).
TEST(InputChecks, FoldersAndFifosAreRefused) {
  test::TempDir dir;
  const std::string folder = dir.file("folder.wkt"), fifo = dir.file("pipe.wkt");
  fs::create_directory(folder);
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string fifo_h5 = dir.file("pipe.h5"), folder_h5 = dir.file("folder.h5");
  fs::create_directory(folder_h5);
  ASSERT_EQ(mkfifo(fifo_h5.c_str(), 0600), 0);
  const std::string fifo_toml = dir.file("pipe.toml");
  ASSERT_EQ(mkfifo(fifo_toml.c_str(), 0600), 0);
  const std::string out = dir.file("run");
  auto expect_refused = [&](const std::string& command, const std::string& message) {
    SCOPED_TRACE(command);
    const auto r = run(command, 10);
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos)
        << "expected '" << message << "' in: " << r.output;
    EXPECT_FALSE(fs::exists(out));
  };
  const std::string synth = bin("ebcs-synthesize") + " -n 500 -q -o " + q(out);
  expect_refused(synth + " -p " + q(folder) + " -g " + q(jaw()),
                 folder + ": is a directory, not a part file");
  expect_refused(synth + " -p " + q(fifo) + " -g " + q(jaw()),
                 fifo + ": is not a regular file (a FIFO)");
  expect_refused(synth + " -p " + q(part()) + " -g " + q(folder),
                 folder + ": is a directory, not a gripper file");
  expect_refused(synth + " -p " + q(part()) + " -g " + q(fifo),
                 fifo + ": is not a regular file (a FIFO)");
  expect_refused(synth + " -p " + q(part()) + " -g " + q(jaw()) + " --config " + q(fifo_toml),
                 fifo_toml + ": is not a regular file (a FIFO)");
  expect_refused(synth + " -p " + q(part()) + " -g " + q(jaw()) + " --config=" + q(folder),
                 folder + ": is a directory, not a config file");
  const std::string mesh_fifo = dir.file("pipe.obj");
  ASSERT_EQ(mkfifo(mesh_fifo.c_str(), 0600), 0);
  expect_refused(synth + " -p " + q(mesh_fifo) + " -g " + q(jaw()),
                 mesh_fifo + ": is not a regular file (a FIFO)");
  expect_refused(bin("ebcs-sample") + " -q -p " + q(fifo) + " -g " + q(jaw()) + " -o " + q(out),
                 fifo + ": is not a regular file (a FIFO)");
  expect_refused(bin("ebcs-sample") + " -q -p " + q(part()) + " -g " + q(folder) + " -o " + q(out),
                 folder + ": is a directory, not a gripper file");
  // Stage files.
  expect_refused(bin("ebcs-triangulate") + " -q " + q(fifo_h5) + " -o " + q(out),
                 fifo_h5 + ": is not a regular file (a FIFO)");
  expect_refused(bin("ebcs-triangulate") + " -q " + q(folder_h5) + " -o " + q(out),
                 folder_h5 + ": is a directory, not an ebcs-samples file");
  expect_refused(bin("ebcs-filtration") + " -q " + q(fifo_h5) + " -o " + q(out),
                 fifo_h5 + ": is not a regular file (a FIFO)");
  expect_refused(
      bin("ebcs-persistence") + " -q " + q(folder_h5) + " " + q(fifo_h5) + " -o " + q(out),
      folder_h5 + ": is a directory, not an ebcs-complex file");
}

// What the process may use, as ebcs::run_cli computes it.
size_t cores() {
  return std::min<size_t>(available_cores(), size_t(tbb::info::default_concurrency()));
}

TEST(InputChecks, ThreadsAreCappedAtTheCores) {
  test::TempDir dir;
  const auto r = run(bin("ebcs-synthesize") + " -p " + q(part()) + " -g " + q(jaw()) + " -o " +
                     q(dir.file("run")) + " -n 1000 --threads 100000000");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string warning = "ebcs-synthesize: warning: --threads 100000000 is more than the " +
                              std::to_string(cores()) + " core(s) this process may use; using " +
                              std::to_string(cores());
  EXPECT_NE(r.output.find(warning), std::string::npos) << r.output;
  // One line, not one per stage.
  EXPECT_EQ(r.output.find("--threads 100000000", r.output.find(warning) + warning.size()),
            std::string::npos)
      << r.output;
  EXPECT_EQ(read_samples(dir.file("run/samples.h5")).threads, int64_t(cores()));
  // Within the cores, the request stands and no warning is given.
  const auto one = run(bin("ebcs-sample") + " -p " + q(part()) + " -g " + q(jaw()) + " -o " +
                       q(dir.file("one.h5")) + " -n 500 --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_EQ(one.output.find("warning"), std::string::npos) << one.output;
  EXPECT_EQ(read_samples(dir.file("one.h5")).threads, 1);
}

TEST(InputChecks, MemoryEstimateRefusesOrWarns) {
  test::TempDir dir;
  const std::string out = dir.file("run");
  const std::string synth =
      bin("ebcs-synthesize") + " -p " + q(part()) + " -g " + q(jaw()) + " -o " + q(out);
  // 50 million samples with 100 MiB available: refused, naming --samples, the estimate and what
  // is available, and nothing is written.
  const auto big = run("env EBCS_TEST_MEM_AVAILABLE_MB=100 " + synth + " -n 50000000");
  EXPECT_EQ(big.exit_code, 2) << big.output;
  EXPECT_NE(big.output.find("--samples 50000000 needs about "), std::string::npos) << big.output;
  EXPECT_NE(big.output.find("more than the 100 MiB available"), std::string::npos) << big.output;
  EXPECT_NE(big.output.find("--force"), std::string::npos) << big.output;
  EXPECT_FALSE(fs::exists(out));
  // A small run with (pretend) 1 MiB available: refused too; under --force a warning, and the
  // run goes on.
  const auto small = run("env EBCS_TEST_MEM_AVAILABLE_MB=1 " + synth + " -n 1000");
  EXPECT_EQ(small.exit_code, 2) << small.output;
  EXPECT_NE(small.output.find("--samples 1000 needs about"), std::string::npos) << small.output;
  EXPECT_FALSE(fs::exists(out));
  const auto forced = run("env EBCS_TEST_MEM_AVAILABLE_MB=1 " + synth + " -n 1000 --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(forced.output.find("warning: --samples 1000 needs about"), std::string::npos)
      << forced.output;
  EXPECT_NE(forced.output.find("going on (--force)"), std::string::npos) << forced.output;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  // ebcs-sample alike.
  const std::string sample = bin("ebcs-sample") + " -p " + q(part()) + " -g " + q(jaw()) + " -o " +
                             q(dir.file("s.h5")) + " -n 1000";
  const auto s = run("env EBCS_TEST_MEM_AVAILABLE_MB=1 " + sample);
  EXPECT_EQ(s.exit_code, 2) << s.output;
  EXPECT_FALSE(fs::exists(dir.file("s.h5")));
  const auto sf = run("env EBCS_TEST_MEM_AVAILABLE_MB=1 " + sample + " --force");
  EXPECT_EQ(sf.exit_code, 0) << sf.output;
  EXPECT_TRUE(fs::exists(dir.file("s.h5")));
  // The estimate grows with the samples.
  EXPECT_GT(synthesize_peak_bytes(2000000, 1), synthesize_peak_bytes(200000, 1));
  EXPECT_GT(synthesize_peak_bytes(200000, 4), synthesize_peak_bytes(200000, 1));
}

TEST(InputChecks, LargeEstimateIsToldInAdvance) {
  setenv("EBCS_TEST_MEM_AVAILABLE_MB", "4096", 1);
  testing::internal::CaptureStderr();
  check_memory(uint64_t(2) << 30, "--samples", 123, false, false);
  const std::string told = testing::internal::GetCapturedStderr();
  EXPECT_NE(told.find("memory: about 2.0 GiB at peak (estimated) for --samples 123, of the 4.0 GiB "
                      "available"),
            std::string::npos)
      << told;
  EXPECT_THROW(check_memory(uint64_t(8) << 30, "--samples", 123, false, true), UsageError);
  EXPECT_NO_THROW(check_memory(uint64_t(8) << 30, "--samples", 123, true, true));
  unsetenv("EBCS_TEST_MEM_AVAILABLE_MB");
}

TEST(InputChecks, EveryStagePrintsProgress) {
  test::TempDir dir;
  const std::string env = "env EBCS_PROGRESS_INTERVAL=0 ";
  const std::string s = dir.file("s.h5"), c = dir.file("c.h5"), f = dir.file("f.h5"),
                    k = dir.file("k.h5");
  auto expect_lines = [&](const std::string& command, const std::vector<std::string>& lines) {
    SCOPED_TRACE(command);
    const auto r = run(env + command);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const std::string& l : lines)
      EXPECT_NE(r.output.find(l), std::string::npos) << "expected '" << l << "' in: " << r.output;
    const auto quiet = run(env + command + " -q");
    EXPECT_EQ(quiet.exit_code, 0) << quiet.output;
    EXPECT_EQ(quiet.output, "") << "-q must silence progress";
  };
  expect_lines(bin("ebcs-sample") + " -p " + q(part()) + " -g " + q(jaw()) + " -n 1500 -o " + q(s),
               {"ebcs-sample: sampling done (1500/1500)"});
  expect_lines(bin("ebcs-triangulate") + " " + q(s) + " -o " + q(c),
               {"ebcs-triangulate: reading " + s, "ebcs-triangulate: triangulating 1500 samples",
                "ebcs-triangulate: triangulation done in ", "ebcs-triangulate: writing " + c});
  expect_lines(
      bin("ebcs-filtration") + " " + q(c) + " -d 90,60 -o " + q(f),
      {"ebcs-filtration: reading " + c, "ebcs-filtration: direction 1/2 (90 deg): ordering",
       "ebcs-filtration: direction 2/2 (60 deg): ordering",
       "ebcs-filtration: direction 2/2 done in "});
  expect_lines(bin("ebcs-persistence") + " " + q(c) + " " + q(f) + " -o " + q(k),
               {"ebcs-persistence: reading " + c,
                "ebcs-persistence: direction 1/2 (90 deg): persistence and cages",
                "ebcs-persistence: direction 2/2 done in "});
  const auto r = run(env + bin("ebcs-synthesize") + " -p " + q(part()) + " -g " + q(jaw()) +
                     " -n 1500 -o " + q(dir.file("run")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string l :
       {"ebcs-synthesize: sampling done", "ebcs-synthesize: triangulating 1500 samples",
        "ebcs-synthesize: filtration and persistence of direction 90 deg"})
    EXPECT_NE(r.output.find(l), std::string::npos) << "expected '" << l << "' in: " << r.output;
}

}  // namespace
}  // namespace ebcs
