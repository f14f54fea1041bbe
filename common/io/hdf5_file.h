#pragma once
// A small RAII layer over the HDF5 C API: the only place in the project that includes hdf5.h.
// Readers throw ebcs::InputError naming the file for anything missing, foreign or truncated.
#include <cstdint>
#include <string>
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
  bool has(const std::string& name) const;           // a child link (group or dataset)

  // Datasets: 1-D, or 2-D with `cols` columns (rows = size / cols). Chunked + deflate for
  // large arrays is the writer's choice; readers do not care.
  void write(const std::string& name, const std::vector<double>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<float>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<int64_t>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<int32_t>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<int8_t>& v, size_t cols = 1) const;
  void write(const std::string& name, const std::vector<uint8_t>& v, size_t cols = 1) const;
  void write_string(const std::string& name, const std::string& text) const;  // a dataset

  // Readers check the element type class and the column count (cols = 0: any 1-D).
  std::vector<double> read_double(const std::string& name, size_t cols = 1) const;
  std::vector<float> read_float(const std::string& name, size_t cols = 1) const;
  std::vector<int64_t> read_int64(const std::string& name, size_t cols = 1) const;
  std::vector<int32_t> read_int32(const std::string& name, size_t cols = 1) const;
  std::vector<int8_t> read_int8(const std::string& name, size_t cols = 1) const;
  std::vector<uint8_t> read_uint8(const std::string& name, size_t cols = 1) const;
  std::string read_string(const std::string& name) const;

  // Scalar attributes on this object.
  void set_attr(const std::string& name, double v) const;
  void set_attr(const std::string& name, int64_t v) const;
  void set_attr(const std::string& name, const std::string& v) const;
  void set_attr(const std::string& name, const char* v) const { set_attr(name, std::string(v)); }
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
  void flush() const;
  void close();
};

}  // namespace ebcs::h5
