#pragma once
// A small RAII layer over the HDF5 C API: the only place in the project that includes hdf5.h.
// Readers throw ebcs::InputError naming the file for anything missing, foreign or truncated.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace ebcs::h5 {

// One open HDF5 object (file or group). Move-only; closes itself.
class Group {
 public:
  Group() = default;
  Group(Group&&) noexcept;
  Group& operator=(Group&&) noexcept;
  Group(const Group&) = delete;
  Group& operator=(const Group&) = delete;
  ~Group();

  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;  // throws InputError if missing
  bool has(const std::string& name) const;          // a child link (group or dataset)
  // Names may be paths ("a/b"); create_group and write create missing intermediate groups.
  // Writing a dataset whose name already exists throws std::runtime_error.
  std::vector<std::string> child_names() const;  // direct children, sorted by name
  std::vector<std::string> attr_names() const;   // attributes of this object, sorted by name
  // The dimensions of a dataset (empty for a scalar). Throws InputError if missing.
  std::vector<uint64_t> shape(const std::string& name) const;

  // Datasets: 1-D (cols = 1), or 2-D with `cols` columns (rows = size / cols; size not a
  // multiple of cols, or cols = 0, throws std::invalid_argument). Storage is the writer's
  // choice (compact when small, else chunked with checksums, uncompressed: docs/formats.md);
  // readers do not care.
  void write(const std::string& name, const std::vector<double>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<float>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<int64_t>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<int32_t>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<int8_t>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<uint8_t>& v, size_t cols = 1) const;
  void write_string(const std::string& name, const std::string& text) const;  // a dataset
  // Rows of K columns written from, and read into, a vector of arrays, without a flat copy
  // (the complex's simplices: a copy of a 200k-sample complex is about 100 MB of memory to
  // fault in). The file holds what write(name, flat, K) writes; read_rows checks what
  // read_*(name, K) checks. Instantiated for double K = 3, int32 K = 2, 3, 4, int8 K = 2, 3, 4.
  template <typename T, size_t K>
  void write_rows(const std::string& name, const std::vector<std::array<T, K>>& v) const;
  template <typename T, size_t K>
  std::vector<std::array<T, K>> read_rows(const std::string& name) const;

  // Readers check the element type exactly (class, size and signedness: an int32 dataset
  // cannot be read with read_int64) and the shape: cols = 1 accepts a 1-D dataset (or 2-D
  // with one column), cols > 1 a 2-D dataset with exactly `cols` columns, cols = 0 any 1-D
  // or 2-D dataset (use shape() to learn its columns). The result is row-major.
  std::vector<double> read_double(const std::string& name, size_t cols = 1) const;
  std::vector<float> read_float(const std::string& name, size_t cols = 1) const;
  std::vector<int64_t> read_int64(const std::string& name, size_t cols = 1) const;
  std::vector<int32_t> read_int32(const std::string& name, size_t cols = 1) const;
  std::vector<int8_t> read_int8(const std::string& name, size_t cols = 1) const;
  std::vector<uint8_t> read_uint8(const std::string& name, size_t cols = 1) const;
  std::string read_string(const std::string& name) const;
  // 1-D string arrays. Strings are written fixed-length UTF-8, null-padded (so a string
  // cannot carry a NUL byte); readers accept fixed- and variable-length strings.
  void write_strings(const std::string& name, const std::vector<std::string>& v) const;
  std::vector<std::string> read_strings(const std::string& name) const;

  // Scalar attributes on this object.
  void set_attr(const std::string& name, double v) const;
  void set_attr(const std::string& name, int64_t v) const;
  void set_attr(const std::string& name, const std::string& v) const;
  void set_attr(const std::string& name, const char* v) const { set_attr(name, std::string(v)); }
  // Any other integer type (int, size_t, bool, ...) is stored as int64 (an unambiguous
  // overload for set_attr("n", 3)); an unsigned value above INT64_MAX throws.
  template <typename T,
            std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, int64_t>, int> = 0>
  void set_attr(const std::string& name, T v) const {
    if constexpr (std::is_unsigned_v<T> && sizeof(T) >= sizeof(int64_t)) {
      if (v > static_cast<T>(std::numeric_limits<int64_t>::max()))
        throw std::invalid_argument("attribute '" + name + "': value exceeds int64");
    }
    set_attr(name, static_cast<int64_t>(v));
  }
  // Attributes are overwritten if present. attr_double reads a floating-point attribute,
  // attr_int any integer attribute, attr_string a fixed- or variable-length string.
  double attr_double(const std::string& name) const;
  int64_t attr_int(const std::string& name) const;
  std::string attr_string(const std::string& name) const;
  bool has_attr(const std::string& name) const;

  const std::string& path() const { return path_; }  // the file's path, for messages

 protected:
  Group(int64_t id, std::string path) : id_(id), path_(std::move(path)) {}
  int64_t id_ = -1;
  std::string path_;
  friend class File;
};

class File : public Group {
 public:
  File() = default;
  File(File&&) noexcept = default;
  File& operator=(File&&) noexcept = default;
  ~File();
  // Creates (truncates) a file. Use through AtomicOutput so a partial file never looks done.
  static File create(const std::string& path);
  // Opens read-only and checks the root attributes `format` == format and
  // `format_version` == version; throws InputError naming the file otherwise (not HDF5,
  // truncated, foreign format, older or newer version).
  static File open(const std::string& path, const std::string& format, int64_t version);
  // Writes the root attributes `format` and `format_version`.
  void set_format(const std::string& format, int64_t version) const;
  // The integrity marker: writes the root attribute `complete` = 1. Call it as the very last
  // write, then close(). open() refuses a file without it ("incomplete file"), so a file
  // whose writer stopped early (an exception unwinding through the writer closes the file
  // cleanly) is never taken for a finished one.
  void mark_complete() const;
  void flush() const;
  // Flushes and closes; throws std::runtime_error if the data could not be written. The
  // destructor closes too but cannot report errors: writers call close() before commit().
  // Closing a closed file does nothing.
  void close();
};

}  // namespace ebcs::h5
