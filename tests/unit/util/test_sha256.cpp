#include "common/util/sha256.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>

#include "common/util/errors.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

TEST(Sha256, Fips180Vectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjk"
                       "lmnopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
            "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// Lengths around the padding boundaries (one or two final blocks); digests from Python's
// hashlib.
TEST(Sha256, PaddingBoundaries) {
  const std::pair<size_t, const char*> cases[] = {
      {55, "9f4390f8d30c2dd92ec9f095b65e2b9ae9b0a925a5258e241c9f1e910f734318"},
      {56, "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a"},
      {63, "7d3e74a05d7db15bce4ad9ec0658ea98e3f06eeecf16b4c6fff2da457ddc2f34"},
      {64, "ffe054fe7ae0cb6dc65c3af9b61d5209f439851db43d0ba5997337df154668eb"},
      {65, "635361c48bb9eab14198e76ea8ab7f1a41685d6ad62aa9146d301d4f17eb0ae0"},
      {119, "31eba51c313a5c08226adf18d4a359cfdfd8d2e816b13f4af952f7ea6584dcfb"},
      {120, "2f3d335432c70b580af0e8e1b3674a7c020d683aa5f73aaaedfdc55af904c21c"},
      {128, "6836cf13bac400e9105071cd6af47084dfacad4e5e302c94bfed24e013afb73e"},
  };
  for (const auto& [n, hex] : cases) EXPECT_EQ(sha256_hex(std::string(n, 'a')), hex) << n;
}

std::string all_bytes_37() {
  std::string s;
  for (int rep = 0; rep < 37; ++rep)
    for (int b = 0; b < 256; ++b) s.push_back(static_cast<char>(b));
  return s;
}
const char* kAllBytes37 = "480d8641d6c1055a8755af19a919c09c6b3f4f57ee7615d67da1f902e8e4c782";

TEST(Sha256, IncrementalInOddPiecesEqualsOneShot) {
  std::string data = all_bytes_37();
  EXPECT_EQ(sha256_hex(data), kAllBytes37);
  for (size_t piece : {1u, 3u, 63u, 64u, 65u, 1000u}) {
    Sha256 h;
    for (size_t i = 0; i < data.size(); i += piece) h.update(data.substr(i, piece));
    std::string d = h.hex();
    EXPECT_EQ(d, kAllBytes37) << piece;
    EXPECT_EQ(h.hex(), d);  // stable after finishing
    EXPECT_THROW(h.update("x"), std::logic_error);
  }
}

// A few MB of non-periodic bytes: many 64 KiB reads in sha256_file_hex and many blocks in one
// EVP call; digest from Python's hashlib (bytes ((i * 131) ^ (i >> 9)) & 255).
std::string large_pattern() {
  std::string s(3 * 1024 * 1024 + 17, '\0');
  for (size_t i = 0; i < s.size(); ++i) s[i] = static_cast<char>(((i * 131) ^ (i >> 9)) & 255);
  return s;
}
const char* kLargePattern = "c6d9b61a69d756b151e98b3d04ce45ec7b3a03a8b8afe64caa866e04383e54a8";

TEST(Sha256, LargeInputOneShotIncrementalAndFile) {
  const std::string data = large_pattern();
  EXPECT_EQ(sha256_hex(data), kLargePattern);
  EXPECT_EQ(sha256_hex(data.data(), data.size()), kLargePattern);
  for (size_t piece : {size_t(4096), size_t(65537), size_t(1 << 20) + 3}) {
    Sha256 h;
    for (size_t i = 0; i < data.size(); i += piece)
      h.update(data.data() + i, std::min(piece, data.size() - i));
    EXPECT_EQ(h.hex(), kLargePattern) << piece;
  }
  test::TempDir dir;
  test::write_file(dir.file("large.bin"), data);
  EXPECT_EQ(sha256_file_hex(dir.file("large.bin")), kLargePattern);
}

TEST(Sha256, EmptyUpdatesAndMove) {
  Sha256 h;
  h.update("", 0);
  h.update("ab");
  h.update(nullptr, 0);
  Sha256 moved = std::move(h);
  moved.update("c");
  EXPECT_EQ(moved.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  Sha256 other;
  other = std::move(moved);
  EXPECT_EQ(other.hex(), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, FileDigestAndMissingFile) {
  test::TempDir dir;
  std::string path = dir.file("bytes.bin");
  test::write_file(path, all_bytes_37());
  EXPECT_EQ(sha256_file_hex(path), kAllBytes37);
  test::write_file(dir.file("empty"), "");
  EXPECT_EQ(sha256_file_hex(dir.file("empty")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  try {
    sha256_file_hex(dir.file("nope.txt"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.file("nope.txt")), std::string::npos) << e.what();
  }
  EXPECT_THROW(sha256_file_hex(dir.path()), InputError);  // a folder cannot be read
}

}  // namespace
}  // namespace ebcs
