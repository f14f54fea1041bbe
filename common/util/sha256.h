#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace ebcs {
// Lower-case hex SHA-256 of the bytes (OpenSSL's EVP implementation, which uses the CPU's SHA
// instructions where there are any; the digests are FIPS 180-4's, as before).
std::string sha256_hex(const std::string& bytes);
std::string sha256_hex(const void* data, size_t n);
std::string sha256_file_hex(const std::string& path);  // throws InputError if unreadable

// Incremental SHA-256, for data that arrives in pieces. Not copyable (it owns an OpenSSL
// context); movable.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(Sha256&& other) noexcept;
  Sha256& operator=(Sha256&& other) noexcept;
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, size_t n);
  void update(const std::string& s) { update(s.data(), s.size()); }
  std::string hex();  // finishes; later calls return the same digest, update() then throws

 private:
  struct Context;  // wraps EVP_MD_CTX; OpenSSL's headers stay in sha256.cpp
  Context* ctx_ = nullptr;
  std::string digest_;  // set once finished
};
}  // namespace ebcs
