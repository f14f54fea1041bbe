#pragma once
// A list of records as one dataset per field of its table (common/util/field_table.h), rows in
// the list's order: what the cages and verify files store of their cages. The writer and the
// reader walk the same table, so they cannot disagree on a field's name, type or shape; the
// reader checks every column's rows against the first's and each value against its field's
// rule, with the messages every stage file reader gives (stage_file.h).
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/io/hdf5_file.h"
#include "common/io/stage_file.h"
#include "common/util/field_table.h"

namespace ebcs {

namespace detail {

template <class S>
std::vector<S> read_column(const h5::Group& g, const std::string& name, size_t width) {
  if constexpr (std::is_same_v<S, double>)
    return g.read_double(name, width);
  else if constexpr (std::is_same_v<S, int64_t>)
    return g.read_int64(name, width);
  else if constexpr (std::is_same_v<S, int32_t>)
    return g.read_int32(name, width);
  else if constexpr (std::is_same_v<S, uint8_t>)
    return g.read_uint8(name, width);
  else if constexpr (std::is_same_v<S, std::string>)
    return g.read_strings(name);
  else
    static_assert(sizeof(S) == 0, "no dataset type for this column");
}

template <class S>
void write_column(const h5::Group& g, const std::string& name, const std::vector<S>& v,
                  size_t width) {
  if constexpr (std::is_same_v<S, std::string>)
    g.write_strings(name, v);
  else
    g.write(name, v, width);
}

// The field's rule on its stored values.
template <class S>
void check_column(const ValueCheck& check, const char* name, FieldRule rule,
                  const std::vector<S>& v) {
  if constexpr (std::is_floating_point_v<S>) {
    switch (rule) {
      case FieldRule::kFinite:
        check.each(name, v, [](double x) { return std::isfinite(x); }, "finite");
        return;
      case FieldRule::kFiniteOrInf:
        check.finite_or_inf(name, v);
        return;
      case FieldRule::kNonNegative:
        check.non_negative(name, v);
        return;
      case FieldRule::kEnergy:
        check.each(name, v, [](double x) { return x >= 0; }, ">= 0 or +inf");
        return;
      case FieldRule::kPose:
        check.poses(name, v);
        return;
      case FieldRule::kAny:
        return;
      default:
        break;
    }
  } else if constexpr (std::is_integral_v<S>) {
    switch (rule) {
      case FieldRule::kIndex:
        check.index(name, v, 0, int64_t(std::numeric_limits<S>::max()));
        return;
      case FieldRule::kFlag:
        check.each(name, v, [](S x) { return x == 0 || x == 1; }, "0 or 1");
        return;
      case FieldRule::kAny:
        return;
      default:
        break;
    }
  } else {
    if (rule == FieldRule::kAny) return;
  }
  throw std::logic_error(std::string("field '") + name + "': its rule does not fit its type");
}

}  // namespace detail

template <class Record, class Table>
void write_columns(const h5::Group& g, const Table& table, const std::vector<Record>& rows) {
  for_each_field(table, [&](const auto& f) {
    using T = std::decay_t<decltype(std::declval<const Record&>().*(f.member))>;
    using Traits = ColumnTraits<T>;
    std::vector<typename Traits::Stored> column;
    column.reserve(rows.size() * Traits::width);
    for (const Record& r : rows) Traits::append(column, r.*(f.member));
    detail::write_column(g, f.name, column, Traits::width);
  });
}

// The records of group `g` (at `prefix` inside `path`, for the messages). Every column must have
// the first column's rows and obey its field's rule.
template <class Record, class Table>
std::vector<Record> read_columns(const h5::Group& g, const Table& table, const std::string& path,
                                 const std::string& prefix) {
  std::vector<Record> rows;
  bool first = true;
  const ValueCheck check(path, prefix);
  for_each_field(table, [&](const auto& f) {
    using T = std::decay_t<decltype(std::declval<const Record&>().*(f.member))>;
    using Traits = ColumnTraits<T>;
    const auto column = detail::read_column<typename Traits::Stored>(g, f.name, Traits::width);
    const size_t n = column.size() / Traits::width;
    if (first)
      rows.resize(n);
    else
      require_rows(path, prefix + f.name, n, rows.size());
    first = false;
    detail::check_column(check, f.name, f.rule, column);
    for (size_t i = 0; i < n; ++i) rows[i].*(f.member) = Traits::at(column, i);
  });
  return rows;
}

}  // namespace ebcs
