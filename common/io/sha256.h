#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace ebcs {
// Lower-case hex SHA-256 of the bytes.
std::string sha256_hex(const std::string& bytes);
std::string sha256_file_hex(const std::string& path);  // throws InputError if unreadable

// Incremental SHA-256 (FIPS 180-4), for data that arrives in pieces.
class Sha256 {
 public:
  Sha256();
  void update(const void* data, size_t n);
  void update(const std::string& s) { update(s.data(), s.size()); }
  std::string hex();  // finishes; later calls return the same digest, update() then throws

 private:
  void block(const unsigned char* p);
  uint32_t h_[8];
  unsigned char buf_[64] = {};
  size_t fill_ = 0;
  uint64_t bytes_ = 0;
  bool finished_ = false;
};
}  // namespace ebcs
