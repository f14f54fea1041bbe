#pragma once
// Copies a stage file with some of its numbers changed, through common/io/hdf5_file.h only:
// what the tests of the readers' value checks use to fabricate a tampered but otherwise valid
// file (right format, complete, every checksum fine). Header-only.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "common/io/hdf5_file.h"
#include "common/util/errors.h"

namespace ebcs::test {

// A numeric dataset's values, whatever its element type: floating point in `real`, integers
// in `integer` (converted back to the stored type on writing, so edits must fit it).
struct NumericData {
  bool is_real = false;
  size_t cols = 1;  // > 1: a row-major 2-D array
  std::vector<double> real;
  std::vector<int64_t> integer;
  size_t rows() const { return (is_real ? real.size() : integer.size()) / cols; }
};

// Called with each numeric dataset's path inside the file ("directions/0/order") and values.
using DatasetEdit = std::function<void(const std::string& name, NumericData& data)>;

namespace rewrite_detail {

enum class Kind { kDouble, kFloat, kInt64, kInt32, kInt8, kUint8, kString, kStrings };

template <typename T>
std::vector<int64_t> widen(const std::vector<T>& v) {
  return std::vector<int64_t>(v.begin(), v.end());
}
template <typename T>
std::vector<T> narrow(const std::vector<int64_t>& v) {
  std::vector<T> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = static_cast<T>(v[i]);
  return out;
}

// Reads dataset `name` of `g` as whichever type it has (each reader refuses other types).
inline Kind read_any(const h5::Group& g, const std::string& name, NumericData& d) {
  const std::vector<uint64_t> shape = g.shape(name);
  d.cols = shape.size() == 2 ? size_t(shape[1]) : 1;
  const size_t cols = d.cols;
  d.is_real = true;
  try {
    d.real = g.read_double(name, cols);
    return Kind::kDouble;
  } catch (const InputError&) {}
  try {
    const std::vector<float> f = g.read_float(name, cols);
    d.real.assign(f.begin(), f.end());
    return Kind::kFloat;
  } catch (const InputError&) {}
  d.is_real = false;
  try {
    d.integer = g.read_int64(name, cols);
    return Kind::kInt64;
  } catch (const InputError&) {}
  try {
    d.integer = widen(g.read_int32(name, cols));
    return Kind::kInt32;
  } catch (const InputError&) {}
  try {
    d.integer = widen(g.read_int8(name, cols));
    return Kind::kInt8;
  } catch (const InputError&) {}
  try {
    d.integer = widen(g.read_uint8(name, cols));
    return Kind::kUint8;
  } catch (const InputError&) {}
  return shape.empty() ? Kind::kString : Kind::kStrings;
}

inline void copy_attrs(const h5::Group& from, const h5::Group& to) {
  for (const std::string& a : from.attr_names()) {
    try {
      to.set_attr(a, from.attr_int(a));
      continue;
    } catch (const InputError&) {}
    try {
      to.set_attr(a, from.attr_double(a));
      continue;
    } catch (const InputError&) {}
    to.set_attr(a, from.attr_string(a));
  }
}

inline void copy_group(const h5::Group& from, const h5::Group& to, const std::string& prefix,
                       const DatasetEdit& edit) {
  copy_attrs(from, to);
  for (const std::string& child : from.child_names()) {
    const std::string name = prefix + child;
    h5::Group sub;
    bool is_group = true;
    try {
      sub = from.open_group(child);
    } catch (const InputError&) {
      is_group = false;  // a dataset
    }
    if (is_group) {
      copy_group(sub, to.create_group(child), name + "/", edit);
      continue;
    }
    NumericData d;
    const Kind kind = read_any(from, child, d);
    if (kind == Kind::kString) {
      to.write_string(child, from.read_string(child));
      continue;
    }
    if (kind == Kind::kStrings) {
      to.write_strings(child, from.read_strings(child));
      continue;
    }
    if (edit) edit(name, d);
    switch (kind) {
      case Kind::kDouble:
        to.write(child, d.real, d.cols);
        break;
      case Kind::kFloat:
        to.write(child, std::vector<float>(d.real.begin(), d.real.end()), d.cols);
        break;
      case Kind::kInt64:
        to.write(child, d.integer, d.cols);
        break;
      case Kind::kInt32:
        to.write(child, narrow<int32_t>(d.integer), d.cols);
        break;
      case Kind::kInt8:
        to.write(child, narrow<int8_t>(d.integer), d.cols);
        break;
      case Kind::kUint8:
        to.write(child, narrow<uint8_t>(d.integer), d.cols);
        break;
      default:
        break;
    }
  }
}

}  // namespace rewrite_detail

// Writes `to` as a copy of the stage file `from` (of `format` / `version`): every group,
// attribute and dataset, each numeric dataset passed through `edit` first.
inline void rewrite_h5(const std::string& from, const std::string& to, const std::string& format,
                       int64_t version, const DatasetEdit& edit) {
  const h5::File in = h5::File::open(from, format, version);
  h5::File out = h5::File::create(to);
  rewrite_detail::copy_group(in, out, "", edit);
  out.close();
}

// The numeric datasets of a stage file, paths inside it, in file order.
inline std::vector<std::string> numeric_datasets(const std::string& path, const std::string& format,
                                                 int64_t version) {
  std::vector<std::string> names;
  const h5::File in = h5::File::open(path, format, version);
  h5::File scratch = h5::File::create(path + ".scan.h5");
  rewrite_detail::copy_group(in, scratch, "",
                             [&](const std::string& name, NumericData&) { names.push_back(name); });
  scratch.close();
  std::remove((path + ".scan.h5").c_str());
  return names;
}

}  // namespace ebcs::test
