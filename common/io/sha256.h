#pragma once
#include <string>

namespace ebcs {
// Lower-case hex SHA-256 of the bytes.
std::string sha256_hex(const std::string& bytes);
std::string sha256_file_hex(const std::string& path);  // throws InputError if unreadable
}  // namespace ebcs
