#pragma once
// What every stage file shares (docs/formats.md): written atomically, root attributes format
// and format_version, the stage's own datasets, then groups provenance and timings and the
// `complete` marker; and the readers' checks: a set of columns all have the same rows, and
// every number read obeys its kind's rules (ValueCheck). Used by every common/io/*_file.cpp.
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "common/io/hdf5_file.h"
#include "common/util/errors.h"

namespace ebcs {

// Writes `path` through an AtomicOutput: creates the file, sets format/format_version, calls
// `body` for the stage's datasets and attributes, writes provenance (tool, threads,
// provenance_parameters) and timings, marks it complete, closes it and commits the rename.
// Nothing is published if `body` (or any step) throws.
void write_stage_file(const std::string& path, const char* format, int64_t version,
                      const std::string& tool, int64_t threads,
                      const std::map<std::string, std::string>& provenance_parameters,
                      const std::map<std::string, double>& timings,
                      const std::function<void(h5::File&)>& body);

// Throws InputError("<path>: dataset '<what>' has <got> rows, expected <want>") unless
// got == want.
void require_rows(const std::string& path, const std::string& what, size_t got, size_t want);

// Checks a set of datasets against one row count: RowCheck rows(path, "cages/", n);
// rows("pose", pose.size() / 3); rows("potential", pot.size()); ... (names are prefixed).
class RowCheck {
 public:
  RowCheck(std::string path, std::string prefix, size_t want)
      : path_(std::move(path)), prefix_(std::move(prefix)), want_(want) {}
  const RowCheck& operator()(const std::string& name, size_t got) const {
    require_rows(path_, prefix_ + name, got, want_);
    return *this;
  }

 private:
  std::string path_, prefix_;
  size_t want_;
};

// A file that opens and reads cleanly but holds a number against its kind's rules (NaN, a
// negative radius, an index out of range, an order that is not the filtration order). No
// ebcs stage writes one, so unlike a cut or foreign file (which ebcs-synthesize redoes) it is
// refused wherever it is read: exit 3, never a crash and never silently overwritten.
struct InvalidValueError : InputError {
  using InputError::InputError;
};

// Common rules, as predicates for ValueCheck::attr and ValueCheck::each. NaN never passes.
namespace rule {
inline bool finite(double v) { return std::isfinite(v); }
inline bool positive(double v) { return std::isfinite(v) && v > 0; }
inline bool non_negative(double v) { return std::isfinite(v) && v >= 0; }
inline bool count(int64_t v) { return v >= 0; }
}  // namespace rule

// A dataset as read, element by element in row-major order: a flat vector, or the rows of a
// vector of arrays (read_rows) seen as one.
template <typename T>
struct FlatView {
  const T* data;
  size_t size;
  FlatView(const std::vector<T>& v) : data(v.data()), size(v.size()) {}
  template <size_t K>
  FlatView(const std::vector<std::array<T, K>>& v)
      : data(v.empty() ? nullptr : v.front().data()), size(v.size() * K) {}
};
template <typename C>
struct FlatElement;
template <typename T>
struct FlatElement<std::vector<T>> {
  using type = T;
};
template <typename T, size_t K>
struct FlatElement<std::vector<std::array<T, K>>> {
  using type = T;
};
template <typename C>
using flat_element_t = typename FlatElement<C>::type;

// The number checks of a reader, one linear pass each. The first bad element throws
// InvalidValueError naming the file, the dataset (prefix + name, its path inside the file)
// and the row: "samples.h5: dataset 'radius' row 17 is -0.5 (must be >= 0)"; with
// cols > 1 the dataset is row-major and the message names the column too. `col` < 0 checks
// every column, else only that one.
class ValueCheck {
 public:
  ValueCheck(std::string path, std::string prefix = "")
      : path_(std::move(path)), prefix_(std::move(prefix)) {}

  template <typename C, typename Ok>
  const ValueCheck& each(const std::string& name, const C& c, Ok ok, const char* rule,
                         size_t cols = 1, int col = -1) const {
    return each_view(name, FlatView<flat_element_t<C>>(c), ok, rule, cols, col);
  }
  // Common rules. NaN never passes; +inf only where said.
  const ValueCheck& finite(const std::string& name, FlatView<double> v, size_t cols = 1,
                           int col = -1) const {
    return each_view(name, v, rule::finite, "finite", cols, col);
  }
  const ValueCheck& non_negative(const std::string& name, const std::vector<double>& v) const {
    return each(name, v, rule::non_negative, "finite and >= 0");
  }
  // A value or +inf (energies, levels, filtration values): not NaN, not -inf.
  const ValueCheck& finite_or_inf(const std::string& name, const std::vector<double>& v) const {
    return each(
        name, v, [](double x) { return x == x && x != -INFINITY; }, "finite or +inf");
  }
  // Poses (x, y, theta), N x 3: x and y finite, theta in [0, 2 pi).
  const ValueCheck& poses(const std::string& name, const std::vector<double>& v) const;
  template <typename C>
  const ValueCheck& index(const std::string& name, const C& v, int64_t lo, int64_t hi,
                          size_t cols = 1, int col = -1) const {
    using T = flat_element_t<C>;
    const std::string rule = "in [" + std::to_string(lo) + ", " + std::to_string(hi) + ")";
    return each(
        name, v, [&](T x) { return int64_t(x) >= lo && int64_t(x) < hi; }, rule.c_str(), cols, col);
  }
  const ValueCheck& flag(const std::string& name, const std::vector<uint8_t>& v) const {
    return each(
        name, v, [](uint8_t x) { return x <= 1; }, "0 or 1");
  }
  // Strictly increasing from row to row (attempt indices, birth triangles).
  template <typename T>
  const ValueCheck& increasing(const std::string& name, const std::vector<T>& v) const {
    for (size_t i = 1; i < v.size(); ++i)
      if (!(v[i - 1] < v[i]))
        fail(name, i, 1, text(v[i]),
             ("greater than row " + std::to_string(i - 1) + "'s " + text(v[i - 1])).c_str());
    return *this;
  }
  // An attribute of the group at `prefix`: "<path>: attribute 'sampling/box_xmin' is nan
  // (must be finite)".
  template <typename T, typename Ok>
  const ValueCheck& attr(const std::string& name, T v, Ok ok, const char* rule) const {
    if (!ok(v)) fail_attr(name, text(v), rule);
    return *this;
  }

  template <typename T, typename Ok>
  const ValueCheck& each_view(const std::string& name, FlatView<T> v, Ok ok, const char* rule,
                              size_t cols, int col) const {
    const size_t step = col < 0 ? 1 : cols;
    for (size_t i = col < 0 ? 0 : size_t(col); i < v.size; i += step)
      if (!ok(v.data[i])) fail(name, i, cols, text(v.data[i]), rule);
    return *this;
  }

  [[noreturn]] void fail(const std::string& name, size_t element, size_t cols,
                         const std::string& value, const char* rule) const;
  [[noreturn]] void fail_attr(const std::string& name, const std::string& value,
                              const char* rule) const;
  // What the messages start with: "<path>: dataset '<prefix><name>'".
  std::string dataset(const std::string& name) const;

  template <typename T>
  static std::string text(T v) {
    if constexpr (std::is_floating_point_v<T>)
      return format_number(double(v));
    else
      return std::to_string(int64_t(v));
  }

 private:
  std::string path_, prefix_;
};

}  // namespace ebcs
