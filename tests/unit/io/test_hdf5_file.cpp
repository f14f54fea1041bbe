#include "common/io/hdf5_file.h"

#include <gtest/gtest.h>
// Only to fabricate files as a foreign writer (h5py, another tool) would: project code never
// includes hdf5.h outside common/io/hdf5_file.cpp.
#include <hdf5.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "common/io/provenance.h"
#include "common/util/errors.h"
#include "support/test_support.h"

namespace ebcs::h5 {
namespace {

using test::TempDir;

// Runs f, expects an InputError whose message contains every one of `parts`.
template <typename F>
void expect_input_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

void write_complete(const std::string& path, const std::string& format, int64_t version,
                    bool complete = true) {
  File f = File::create(path);
  f.set_format(format, version);
  f.write("x", std::vector<double>{1, 2, 3});
  if (complete) f.mark_complete();
  f.close();
}

template <typename T>
std::vector<T> ramp(size_t n, double scale) {
  std::vector<T> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<T>(static_cast<double>(i % 113) * scale - 7);
  return v;
}

TEST(Hdf5File, RoundTripEveryTypeAndShape) {
  TempDir dir;
  std::string path = dir.file("all.h5");
  // 300007 rows x 3 doubles is ~7 MB: chunked, with a partial last chunk.
  auto d1 = ramp<double>(1001, 0.25), d2 = ramp<double>(300007 * 3, 1.5);
  auto f1 = ramp<float>(17, 0.5), f2 = ramp<float>(40 * 4, 0.125);
  auto l1 = ramp<int64_t>(1000, 1e12), l2 = ramp<int64_t>(200000 * 2, 3);
  auto i1 = ramp<int32_t>(999, 1), i2 = ramp<int32_t>(5 * 7, 11);
  auto c1 = ramp<int8_t>(200, 1), c2 = ramp<int8_t>(9 * 3, 1);
  auto u1 = ramp<uint8_t>(256, 1), u2 = ramp<uint8_t>(2000000, 1);  // 2 MB: chunked
  u2[1999999] = 255;
  {
    File f = File::create(path);
    f.set_format("ebcs-test", 1);
    f.write("d1", d1);
    f.write("d2", d2, 3);
    f.write("f1", f1);
    f.write("f2", f2, 4);
    f.write("l1", l1);
    f.write("l2", l2, 2);
    f.write("i1", i1);
    f.write("i2", i2, 7);
    f.write("c1", c1);
    f.write("c2", c2, 3);
    f.write("u1", u1);
    f.write("u2", u2, 1);
    f.write("empty_d", std::vector<double>{});
    f.write("empty_i2", std::vector<int32_t>{}, 4);
    f.mark_complete();
    f.close();
    f.close();  // closing twice does nothing
  }
  File f = File::open(path, "ebcs-test", 1);
  EXPECT_EQ(f.read_double("d1"), d1);
  EXPECT_EQ(f.read_double("d2", 3), d2);
  EXPECT_EQ(f.read_float("f1"), f1);
  EXPECT_EQ(f.read_float("f2", 4), f2);
  EXPECT_EQ(f.read_int64("l1"), l1);
  EXPECT_EQ(f.read_int64("l2", 2), l2);
  EXPECT_EQ(f.read_int32("i1"), i1);
  EXPECT_EQ(f.read_int32("i2", 7), i2);
  EXPECT_EQ(f.read_int8("c1"), c1);
  EXPECT_EQ(f.read_int8("c2", 3), c2);
  EXPECT_EQ(f.read_uint8("u1"), u1);
  EXPECT_EQ(f.read_uint8("u2"), u2);
  EXPECT_TRUE(f.read_double("empty_d").empty());
  EXPECT_TRUE(f.read_int32("empty_i2", 4).empty());
  EXPECT_EQ(f.shape("d2"), (std::vector<uint64_t>{300007, 3}));
  EXPECT_EQ(f.shape("d1"), (std::vector<uint64_t>{1001}));
  EXPECT_EQ(f.shape("empty_i2"), (std::vector<uint64_t>{0, 4}));
  EXPECT_EQ(f.read_double("d2", 0), d2);  // cols = 0: any shape, row-major
  EXPECT_EQ(f.read_double("d1", 0), d1);
  EXPECT_EQ(f.attr_string("format"), "ebcs-test");
  EXPECT_EQ(f.attr_int("format_version"), 1);
  EXPECT_EQ(f.attr_int("complete"), 1);
}

// Rows written from and read into vectors of arrays are the flat datasets write(name, v, K)
// gives: either reader reads either writer's dataset, and read_rows checks the columns.
TEST(Hdf5File, RowsAreTheFlatDatasets) {
  TempDir dir;
  std::string path = dir.file("rows.h5");
  std::vector<std::array<double, 3>> d(300007);  // ~7 MB: chunked, a partial last chunk
  for (size_t i = 0; i < d.size(); ++i) d[i] = {0.5 * double(i), -double(i), 1e-300 * double(i)};
  std::vector<std::array<int32_t, 4>> t(1000);
  for (size_t i = 0; i < t.size(); ++i)
    t[i] = {int32_t(i), -int32_t(i), int32_t(3 * i), std::numeric_limits<int32_t>::max()};
  std::vector<std::array<int8_t, 2>> c = {{0, 1}, {-128, 127}, {5, -5}};
  const std::vector<int32_t> flat3 = ramp<int32_t>(3 * 500, 7);
  {
    File f = File::create(path);
    f.set_format("ebcs-test", 1);
    f.write_rows("d", d);
    f.write_rows("t", t);
    f.write_rows("c", c);
    f.write_rows("empty", std::vector<std::array<int32_t, 2>>{});
    f.write("flat3", flat3, 3);
    f.mark_complete();
    f.close();
  }
  File f = File::open(path, "ebcs-test", 1);
  EXPECT_EQ((f.read_rows<double, 3>("d")), d);
  EXPECT_EQ((f.read_rows<int32_t, 4>("t")), t);
  EXPECT_EQ((f.read_rows<int8_t, 2>("c")), c);
  EXPECT_TRUE((f.read_rows<int32_t, 2>("empty")).empty());
  EXPECT_EQ(f.shape("d"), (std::vector<uint64_t>{300007, 3}));
  EXPECT_EQ(f.shape("empty"), (std::vector<uint64_t>{0, 2}));
  const std::vector<double> dflat = f.read_double("d", 3);
  ASSERT_EQ(dflat.size(), 3 * d.size());
  EXPECT_EQ(dflat[3 * 1234 + 1], d[1234][1]);
  const auto rows3 = f.read_rows<int32_t, 3>("flat3");
  ASSERT_EQ(rows3.size(), 500u);
  EXPECT_EQ(rows3[17][2], flat3[3 * 17 + 2]);
  // The readers' type and shape checks hold for rows too.
  EXPECT_THROW((f.read_rows<int32_t, 3>("t")), InputError);  // 4 columns
  EXPECT_THROW((f.read_rows<int8_t, 4>("t")), InputError);   // int32
  EXPECT_THROW((f.read_rows<double, 3>("missing")), InputError);
}

TEST(Hdf5File, ExtremeValuesSurvive) {
  TempDir dir;
  std::string path = dir.file("x.h5");
  std::vector<double> d = {
      std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
      std::numeric_limits<double>::denorm_min(), -0.0, std::numeric_limits<double>::max()};
  std::vector<int64_t> l = {std::numeric_limits<int64_t>::min(),
                            std::numeric_limits<int64_t>::max()};
  {
    File f = File::create(path);
    f.set_format("t", 1);
    f.write("d", d);
    f.write("l", l);
    f.write("nan", std::vector<double>{std::nan("")});
    f.set_attr("inf", std::numeric_limits<double>::infinity());
    f.mark_complete();
    f.close();
  }
  File f = File::open(path, "t", 1);
  EXPECT_EQ(f.read_double("d"), d);
  EXPECT_TRUE(std::signbit(f.read_double("d")[3]));
  EXPECT_EQ(f.read_int64("l"), l);
  EXPECT_TRUE(std::isnan(f.read_double("nan")[0]));
  EXPECT_EQ(f.attr_double("inf"), std::numeric_limits<double>::infinity());
}

TEST(Hdf5File, StringsAttributesAndGroups) {
  TempDir dir;
  std::string path = dir.file("s.h5");
  std::string big(200000, 'w');
  for (size_t i = 0; i < big.size(); i += 7) big[i] = char('a' + i % 26);
  const std::string utf8 = "POLYGON((0 0, 1 0, 0 1)) \xce\xb8 \xe2\x88\x9e";
  {
    File f = File::create(path);
    f.set_format("ebcs-test", 3);
    f.write_string("wkt", utf8);
    f.write_string("empty", "");
    f.write_string("big", big);
    f.write_strings("names", {"alpha", "", "a longer name", "\xce\xb8"});
    f.write_strings("no_names", {});
    Group g = f.create_group("g");
    Group deep = g.create_group("h/i");  // intermediate groups created
    deep.write("v", std::vector<int32_t>{4, 5});
    f.write("g/h/w", std::vector<int32_t>{6});  // through a path
    g.set_attr("pi", 3.25);
    g.set_attr("n", int64_t(-5));
    g.set_attr("small", 7);               // int
    g.set_attr("size", size_t(1) << 40);  // size_t
    g.set_attr("flag", true);
    g.set_attr("text", "hello");
    g.set_attr("empty_text", std::string());
    g.set_attr("long_text", big);                   // > 64 KiB: needs the 1.8 object format
    g.set_attr("n", int64_t(9));                    // overwrite, type kept
    g.set_attr("pi", std::string("now a string"));  // overwrite, type changed
    EXPECT_THROW(g.set_attr("huge", std::numeric_limits<uint64_t>::max()), std::invalid_argument);
    EXPECT_THROW(g.set_attr("nul", std::string("a\0b", 3)), std::invalid_argument);
    EXPECT_THROW(f.write_string("nul", std::string("a\0b", 3)), std::invalid_argument);
    f.mark_complete();
    f.close();
  }
  File f = File::open(path, "ebcs-test", 3);
  EXPECT_EQ(f.read_string("wkt"), utf8);
  EXPECT_EQ(f.read_string("empty"), "");
  EXPECT_EQ(f.read_string("big"), big);
  EXPECT_EQ(f.read_strings("names"),
            (std::vector<std::string>{"alpha", "", "a longer name", "\xce\xb8"}));
  EXPECT_TRUE(f.read_strings("no_names").empty());
  EXPECT_TRUE(f.has("g"));
  EXPECT_TRUE(f.has("g/h/i"));
  EXPECT_TRUE(f.has("g/h/i/v"));
  EXPECT_TRUE(f.has("/g/h/w"));
  EXPECT_FALSE(f.has("g/nope"));
  EXPECT_FALSE(f.has("nope/deeper/still"));
  EXPECT_FALSE(f.has(""));
  Group g = f.open_group("g");
  EXPECT_EQ(g.open_group("h").open_group("i").read_int32("v"), (std::vector<int32_t>{4, 5}));
  EXPECT_EQ(f.open_group("g/h").read_int32("w"), (std::vector<int32_t>{6}));
  EXPECT_EQ(g.attr_string("pi"), "now a string");
  EXPECT_EQ(g.attr_int("n"), 9);
  EXPECT_EQ(g.attr_int("small"), 7);
  EXPECT_EQ(g.attr_int("size"), int64_t(1) << 40);
  EXPECT_EQ(g.attr_int("flag"), 1);
  EXPECT_EQ(g.attr_string("text"), "hello");
  EXPECT_EQ(g.attr_string("empty_text"), "");
  EXPECT_EQ(g.attr_string("long_text"), big);
  EXPECT_TRUE(g.has_attr("text"));
  EXPECT_FALSE(g.has_attr("nope"));
  EXPECT_EQ(g.attr_names(), (std::vector<std::string>{"empty_text", "flag", "long_text", "n", "pi",
                                                      "size", "small", "text"}));
  EXPECT_EQ(g.child_names(), (std::vector<std::string>{"h"}));
  EXPECT_EQ(f.child_names(),
            (std::vector<std::string>{"big", "empty", "g", "names", "no_names", "wkt"}));
  EXPECT_EQ(g.path(), path);
}

TEST(Hdf5File, WrongTypeOrShapeIsInputError) {
  TempDir dir;
  std::string path = dir.file("t.h5");
  {
    File f = File::create(path);
    f.set_format("t", 1);
    Group g = f.create_group("grp");
    g.write("i32", std::vector<int32_t>{1, 2, 3});
    g.write("u8", std::vector<uint8_t>{1, 2, 3});
    g.write("f32", std::vector<float>{1, 2, 3});
    g.write("m", std::vector<double>(12, 1.0), 3);
    g.write("m1", std::vector<double>(4, 1.0), 1);
    g.write_string("s", "text");
    g.set_attr("a_str", "x");
    g.set_attr("a_int", int64_t(3));
    g.set_attr("a_dbl", 1.5);
    f.mark_complete();
    f.close();
  }
  File f = File::open(path, "t", 1);
  Group g = f.open_group("grp");
  expect_input_error([&] { g.read_int64("i32"); }, {path, "grp/i32", "int32", "int64"});
  expect_input_error([&] { g.read_double("i32"); }, {path, "grp/i32", "int32", "float64"});
  expect_input_error([&] { g.read_int8("u8"); }, {path, "uint8", "int8"});
  expect_input_error([&] { g.read_double("f32"); }, {path, "float32", "float64"});
  expect_input_error([&] { g.read_double("s"); }, {path, "grp/s", "string"});
  expect_input_error([&] { g.read_string("m"); }, {path, "grp/m", "float64", "string"});
  expect_input_error([&] { g.read_strings("s"); }, {path, "grp/s", "1-D"});
  expect_input_error([&] { g.read_double("m"); }, {path, "grp/m", "2-D (4 x 3)", "1-D"});
  expect_input_error([&] { g.read_double("m", 2); }, {path, "grp/m", "2 columns"});
  expect_input_error([&] { g.read_int32("i32", 3); }, {path, "grp/i32", "3 columns"});
  EXPECT_EQ(g.read_double("m1").size(), 4u);
  expect_input_error([&] { g.read_double("m1", 2); }, {path, "grp/m1"});
  expect_input_error([&] { f.read_double("grp"); }, {path, "'grp' is a group"});
  expect_input_error([&] { g.open_group("i32"); }, {path, "grp/i32", "not a group"});
  expect_input_error([&] { g.attr_int("a_str"); }, {path, "grp/a_str", "string", "integer"});
  expect_input_error([&] { g.attr_double("a_int"); }, {path, "grp/a_int", "int64"});
  expect_input_error([&] { g.attr_string("a_dbl"); }, {path, "grp/a_dbl", "float64"});
}

TEST(Hdf5File, MissingObjectsNameFileAndPath) {
  TempDir dir;
  std::string path = dir.file("m.h5");
  {
    File f = File::create(path);
    f.set_format("t", 1);
    f.create_group("x");
    f.mark_complete();
    f.close();
  }
  File f = File::open(path, "t", 1);
  Group x = f.open_group("x");
  expect_input_error([&] { x.read_double("y"); }, {path + ": missing dataset 'x/y'"});
  expect_input_error([&] { f.read_double("x/y"); }, {path + ": missing dataset 'x/y'"});
  expect_input_error([&] { f.read_int32("a/b/c"); }, {path + ": missing dataset 'a/b/c'"});
  expect_input_error([&] { x.read_string("s"); }, {path + ": missing dataset 'x/s'"});
  expect_input_error([&] { f.shape("q"); }, {path + ": missing dataset 'q'"});
  expect_input_error([&] { f.open_group("x/z"); }, {path + ": missing group 'x/z'"});
  expect_input_error([&] { x.attr_double("tol"); }, {path + ": missing attribute 'x/tol'"});
  expect_input_error([&] { f.attr_string("tool"); }, {path + ": missing attribute 'tool'"});
}

TEST(Hdf5File, WriterMisuseThrows) {
  TempDir dir;
  File f = File::create(dir.file("w.h5"));
  f.write("a", std::vector<double>{1});
  EXPECT_THROW(f.write("a", std::vector<double>{2}), std::runtime_error);
  EXPECT_THROW(f.write_string("a", "x"), std::runtime_error);
  EXPECT_THROW(f.write("b", std::vector<double>{1, 2, 3}, 2), std::invalid_argument);
  EXPECT_THROW(f.write("c", std::vector<double>{1, 2, 3}, 0), std::invalid_argument);
  EXPECT_THROW(File::create(dir.file("no/such/folder/x.h5")), std::runtime_error);
  f.close();
  EXPECT_THROW(f.write("d", std::vector<double>{1}), std::logic_error);  // after close
}

TEST(Hdf5File, OpenChecksFormatVersionAndCompleteness) {
  TempDir dir;
  std::string good = dir.file("good.h5"), foreign = dir.file("foreign.h5"),
              old_v = dir.file("old.h5"), new_v = dir.file("new.h5"),
              incomplete = dir.file("incomplete.h5"), bare = dir.file("bare.h5");
  write_complete(good, "ebcs-samples", 2);
  write_complete(foreign, "ebcs-complex", 2);
  write_complete(old_v, "ebcs-samples", 1);
  write_complete(new_v, "ebcs-samples", 3);
  write_complete(incomplete, "ebcs-samples", 2, false);
  {
    File f = File::create(bare);  // HDF5, but no format attribute
    f.write("x", std::vector<double>{1});
    f.close();
  }
  EXPECT_NO_THROW(File::open(good, "ebcs-samples", 2));
  expect_input_error([&] { File::open(foreign, "ebcs-samples", 2); },
                     {foreign, "foreign format 'ebcs-complex' (expected 'ebcs-samples')"});
  expect_input_error([&] { File::open(old_v, "ebcs-samples", 2); },
                     {old_v, "format version 1 is older than supported 2"});
  expect_input_error([&] { File::open(new_v, "ebcs-samples", 2); },
                     {new_v, "format version 3 is newer than supported 2"});
  expect_input_error([&] { File::open(incomplete, "ebcs-samples", 2); },
                     {incomplete, "incomplete file (the writing stage was interrupted)"});
  expect_input_error([&] { File::open(bare, "ebcs-samples", 2); }, {bare, "not an ebcs file"});

  std::string text = dir.file("text.h5"), empty = dir.file("empty.h5");
  test::write_file(text, "POLYGON((0 0, 1 0, 1 1))\n");
  test::write_file(empty, "");
  expect_input_error([&] { File::open(text, "ebcs-samples", 2); }, {text, "not an HDF5 file"});
  expect_input_error([&] { File::open(empty, "ebcs-samples", 2); }, {empty, "empty file"});
  expect_input_error([&] { File::open(dir.file("none.h5"), "ebcs-samples", 2); },
                     {dir.file("none.h5"), "No such file"});
  expect_input_error([&] { File::open(dir.path(), "ebcs-samples", 2); },
                     {dir.path(), "is a directory, not an ebcs-samples file"});
}

// Files as another writer (h5py) makes them: variable-length strings, other integer types.
TEST(Hdf5File, ReadsVariableLengthStringsFromForeignWriters) {
  TempDir dir;
  std::string path = dir.file("vlen.h5");
  {
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hid_t vs = H5Tcopy(H5T_C_S1);
    H5Tset_size(vs, H5T_VARIABLE);
    hid_t scalar = H5Screate(H5S_SCALAR);
    const char* fmt = "ebcs-test";
    hid_t a = H5Acreate2(f, "format", vs, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, vs, &fmt);
    H5Aclose(a);
    int32_t one = 1;
    a = H5Acreate2(f, "format_version", H5T_STD_I32BE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT32, &one);
    H5Aclose(a);
    uint8_t yes = 1;
    a = H5Acreate2(f, "complete", H5T_STD_U8LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_UINT8, &yes);
    H5Aclose(a);
    const char* words[3] = {"one", "", "three"};
    hsize_t n = 3;
    hid_t space = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(f, "words", vs, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, vs, H5S_ALL, H5S_ALL, H5P_DEFAULT, words);
    H5Dclose(d);
    const char* wkt = "POINT(1 2)";
    d = H5Dcreate2(f, "wkt", vs, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, vs, H5S_ALL, H5S_ALL, H5P_DEFAULT, &wkt);
    H5Dclose(d);
    int16_t shorts[3] = {1, 2, 3};
    d = H5Dcreate2(f, "shorts", H5T_STD_I16LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_INT16, H5S_ALL, H5S_ALL, H5P_DEFAULT, shorts);
    H5Dclose(d);
    double be[3] = {1.5, -2, 4};  // big-endian float64 is still float64
    d = H5Dcreate2(f, "be", H5T_IEEE_F64BE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, be);
    H5Dclose(d);
    H5Sclose(space);
    H5Sclose(scalar);
    H5Tclose(vs);
    H5Fclose(f);
  }
  File f = File::open(path, "ebcs-test", 1);
  EXPECT_EQ(f.attr_string("format"), "ebcs-test");
  EXPECT_EQ(f.read_strings("words"), (std::vector<std::string>{"one", "", "three"}));
  EXPECT_EQ(f.read_string("wkt"), "POINT(1 2)");
  EXPECT_EQ(f.read_double("be"), (std::vector<double>{1.5, -2, 4}));
  expect_input_error([&] { f.read_int32("shorts"); }, {path, "shorts", "int16", "int32"});
}

// A dataset created but never written (a writer that died between create and write, in a
// file that still got a complete mark) must not read back as fill values.
TEST(Hdf5File, UnwrittenDatasetIsAnError) {
  TempDir dir;
  std::string path = dir.file("hole.h5");
  {
    hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t n = 1000, chunk = 100, big = 1000000;
    hid_t space = H5Screate_simple(1, &n, nullptr);
    H5Dclose(H5Dcreate2(f, "contig", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    hid_t d = H5Dcreate2(f, "chunked", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    // write only the first half
    hsize_t start = 0, count = 500;
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &count, nullptr);
    hid_t mem = H5Screate_simple(1, &count, nullptr);
    std::vector<double> half(500, 2.0);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, half.data());
    H5Dclose(d);
    H5Sclose(mem);
    H5Pclose(dcpl);
    H5Sclose(space);
    (void)big;
    H5Fclose(f);
  }
  File f;
  {
    // add the ebcs root attributes through the library
    hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Fclose(id);
  }
  // Re-open for writing through our API is not offered; write the attributes via raw HDF5.
  {
    hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t scalar = H5Screate(H5S_SCALAR);
    hid_t st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, 1);
    hid_t a = H5Acreate2(id, "format", st, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, st, "t");
    H5Aclose(a);
    int64_t one = 1;
    a = H5Acreate2(id, "format_version", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT64, &one);
    H5Aclose(a);
    a = H5Acreate2(id, "complete", H5T_STD_I64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(a, H5T_NATIVE_INT64, &one);
    H5Aclose(a);
    H5Tclose(st);
    H5Sclose(scalar);
    H5Fclose(id);
  }
  f = File::open(path, "t", 1);
  expect_input_error([&] { f.read_double("contig"); }, {path, "contig", "not completely stored"});
  expect_input_error([&] { f.read_double("chunked"); }, {path, "chunked", "5 of its 10 chunks"});
}

TEST(Hdf5File, ProvenanceAndTimingsRoundTrip) {
  TempDir dir;
  std::string path = dir.file("p.h5");
  std::map<std::string, std::string> params = {
      {"alpha", "90"}, {"gripper", "/data/g.wkt"}, {"empty", ""}, {"with space", "x y"}};
  std::map<std::string, double> timings = {{"sample", 1.25}, {"write", 0.0625}};
  {
    File f = File::create(path);
    f.set_format("t", 1);
    write_provenance(f, "ebcs-test-tool", 4, params);
    write_timings(f, timings);
    f.mark_complete();
    f.close();
  }
  File f = File::open(path, "t", 1);
  Provenance p = read_provenance(f);
  EXPECT_EQ(p.tool, "ebcs-test-tool");
  EXPECT_EQ(p.version, EBCS_VERSION);
  EXPECT_EQ(p.threads, 4);
  EXPECT_EQ(p.hostname, host_name());
  EXPECT_EQ(p.parameters, params);
  ASSERT_EQ(p.created_utc.size(), 20u) << p.created_utc;
  EXPECT_EQ(p.created_utc[4], '-');
  EXPECT_EQ(p.created_utc[10], 'T');
  EXPECT_EQ(p.created_utc.back(), 'Z');
  EXPECT_LE(p.created_utc, utc_now_iso8601());
  EXPECT_EQ(read_timings(f), timings);
  EXPECT_TRUE(f.open_group("provenance").has_attr("tool"));
  EXPECT_EQ(f.open_group("timings").attr_double("sample"), 1.25);

  // A file without them is an InputError naming the group.
  std::string bare = dir.file("bare.h5");
  write_complete(bare, "t", 1);
  File b = File::open(bare, "t", 1);
  expect_input_error([&] { read_provenance(b); }, {bare, "missing group 'provenance'"});
  expect_input_error([&] { read_timings(b); }, {bare, "missing group 'timings'"});
}

// --- truncation and corruption ---------------------------------------------------------------

struct Reference {
  std::vector<double> big;     // chunked
  std::vector<int32_t> small;  // contiguous
  std::string text;
};

Reference make_reference_file(const std::string& path) {
  Reference r;
  r.big.resize(120000 * 3);  // 2.9 MB: three chunks
  for (size_t i = 0; i < r.big.size(); ++i) r.big[i] = 0.5 + double(i) * 1e-3;
  r.small.resize(5000);
  std::iota(r.small.begin(), r.small.end(), 1);
  r.text = std::string(3000, 'p');
  File f = File::create(path);
  f.set_format("ebcs-test", 1);
  f.write("big", r.big, 3);
  Group g = f.create_group("g");
  g.write("small", r.small);
  g.write_string("text", r.text);
  write_provenance(f, "t", 1, {{"k", "v"}});
  f.mark_complete();
  f.close();
  return r;
}

// Opens and reads everything; returns normally only if every value is the written one.
void open_and_read_all(const std::string& path, const Reference& r) {
  File f = File::open(path, "ebcs-test", 1);
  if (f.read_double("big", 3) != r.big) throw std::runtime_error("big: silently wrong data");
  Group g = f.open_group("g");
  if (g.read_int32("small") != r.small) throw std::runtime_error("small: silently wrong data");
  if (g.read_string("text") != r.text) throw std::runtime_error("text: silently wrong data");
  if (read_provenance(f).parameters.at("k") != "v") throw std::runtime_error("provenance");
}

TEST(Hdf5File, TruncatedFileNeverReadsSilently) {
  TempDir dir;
  std::string path = dir.file("whole.h5");
  Reference r = make_reference_file(path);
  EXPECT_NO_THROW(open_and_read_all(path, r));
  std::string bytes = test::read_file(path);
  size_t n = bytes.size();
  ASSERT_GT(n, 2800000u);
  std::vector<size_t> cuts = {
      1,          4,         8,        9,       64,      100,   200,   512,       1000,
      2048,       4096,      10000,    n / 10,  n / 4,   n / 3, n / 2, 2 * n / 3, 3 * n / 4,
      n - 100000, n - 10000, n - 2048, n - 512, n - 100, n - 8, n - 1};
  for (size_t cut : cuts) {
    std::string cut_path = dir.file("cut_" + std::to_string(cut) + ".h5");
    test::write_file(cut_path, bytes.substr(0, cut));
    try {
      open_and_read_all(cut_path, r);
      ADD_FAILURE() << "truncated at " << cut << " of " << n << " bytes but read fine";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cut_path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "truncated at " << cut << ": not an InputError: " << e.what();
    }
    std::remove(cut_path.c_str());
  }
}

// A crash or a bad copy can also leave the file at its full length with blocks of zeros
// (unwritten filesystem blocks). Every dataset byte and every metadata object is
// checksummed, so such a file must either read back exactly or throw InputError.
TEST(Hdf5File, ZeroedBlocksNeverReadSilently) {
  TempDir dir;
  std::string path = dir.file("whole.h5");
  Reference r = make_reference_file(path);
  std::string bytes = test::read_file(path);
  size_t n = bytes.size();
  std::vector<std::pair<size_t, size_t>> zeroed;  // [from, to)
  // The tail zeroed from several offsets on.
  for (size_t cut :
       {size_t(0), size_t(100), size_t(4096), n / 3, n / 2, n - 50000, n - 4096, n - 100})
    zeroed.push_back({cut, n});
  // Single 4 KiB blocks zeroed: about 24 spread over the file, plus the last ones (where
  // HDF5 puts most of the metadata it writes at close).
  const size_t stride = std::max<size_t>(1, n / 4096 / 24) * 4096;
  for (size_t at = 0; at < n; at += (at + stride + 4 * 4096 < n ? stride : 4096))
    zeroed.push_back({at, std::min(n, at + 4096)});

  // The reads run in one child process: HDF5 1.10 leaks a little memory on some of its
  // corrupt-metadata error paths (LeakSanitizer would flag this test), and a crash inside
  // HDF5 on a damaged file must fail the test, not end the test program. One result byte
  // per attempt: 0 read back exactly, 1 InputError naming the file, 2 wrong data or another
  // exception, 4 an InputError that does not name the file.
  int results[2];
  ASSERT_EQ(pipe(results), 0);
  fflush(nullptr);
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(results[0]);
    std::string bad_path = dir.file("zeroed.h5");
    for (const auto& [from, to] : zeroed) {
      std::string bad = bytes;
      std::fill(bad.begin() + long(from), bad.begin() + long(to), '\0');
      test::write_file(bad_path, bad);
      char code = 0;
      try {
        open_and_read_all(bad_path, r);  // only returns if the data are exactly right
      } catch (const InputError& e) {
        code = std::string(e.what()).find(bad_path) == std::string::npos ? 4 : 1;
      } catch (const std::exception& e) {
        fprintf(stderr, "zeroed [%zu, %zu): %s\n", from, to, e.what());
        code = 2;
      }
      if (write(results[1], &code, 1) != 1) _exit(9);
    }
    _exit(0);
  }
  close(results[1]);
  std::vector<char> codes;
  char c;
  while (read(results[0], &c, 1) == 1) codes.push_back(c);
  close(results[0]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << "the reader crashed after " << codes.size() << " attempts";
  ASSERT_EQ(codes.size(), zeroed.size());
  int detected = 0;
  for (size_t i = 0; i < codes.size(); ++i) {
    EXPECT_TRUE(codes[i] == 0 || codes[i] == 1)
        << "zeroed [" << zeroed[i].first << ", " << zeroed[i].second << "): code " << int(codes[i]);
    detected += codes[i] == 1;
  }
  EXPECT_GT(detected, int(zeroed.size()) / 2);  // nearly every block of this file holds data
}

// Flipped bytes inside the chunked data are caught by the Fletcher-32 checksum; flipped bytes
// in the file's metadata by HDF5's metadata checksums.
TEST(Hdf5File, CorruptChunksAndMetadataAreInputErrors) {
  TempDir dir;
  std::string path = dir.file("whole.h5");
  Reference r = make_reference_file(path);
  std::string bytes = test::read_file(path);
  size_t n = bytes.size();
  for (size_t at : {n / 4, n / 2, 3 * n / 5}) {  // inside "big" (2.9 MB of the ~3 MB)
    std::string bad = bytes;
    bad[at] = char(bad[at] ^ 0x5a);
    std::string bad_path = dir.file("bad.h5");
    test::write_file(bad_path, bad);
    EXPECT_THROW(open_and_read_all(bad_path, r), InputError) << "flip at " << at;
  }
  // The superblock (first bytes) carries a checksum in the 1.8 format.
  std::string bad = bytes;
  bad[20] = char(bad[20] ^ 0x01);
  test::write_file(dir.file("bad_sb.h5"), bad);
  EXPECT_THROW(open_and_read_all(dir.file("bad_sb.h5"), r), InputError);
}

}  // namespace
}  // namespace ebcs::h5
