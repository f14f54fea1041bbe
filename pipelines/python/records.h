#pragma once
// The library's records as Python dicts of numbers and numpy arrays, one owner per record:
// what ebcs.synthesize and ebcs.verify return and what the stage file readers return use the
// same conversions (theta in degrees, as cages.csv and summary.json give it).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <type_traits>
#include <vector>

#include "common/cages/cages.h"
#include "common/util/field_table.h"
#include "common/verify/verified_cages.h"

namespace ebcs::python {

template <class T>
pybind11::array_t<T> vector_array(const std::vector<T>& v) {
  pybind11::array_t<T> a{pybind11::ssize_t(v.size())};
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

template <class T, size_t N>
pybind11::array_t<T> rows_array(const std::vector<std::array<T, N>>& v) {
  pybind11::array_t<T> a({pybind11::ssize_t(v.size()), pybind11::ssize_t(N)});
  T* out = a.mutable_data();
  for (const auto& row : v)
    for (size_t k = 0; k < N; ++k) *out++ = row[k];
  return a;
}

// A record's fields (its field table, common/util/field_table.h) as dict items, numbers as
// Python numbers, flags as bools.
struct DictSink {
  pybind11::dict& out;
  template <class V>
  void operator()(const char* name, const TableColumn&, const V& v) {
    out[name] = v;
  }
};

// The numpy type of each reported column of a table: (name, "f8" | "i8" | "?" | "O") pairs.
template <class Record, class Table>
pybind11::tuple report_dtype(const Table& table) {
  pybind11::list columns;
  report_fields(table, Record{}, [&](const char* name, const TableColumn&, const auto& v) {
    using V = std::decay_t<decltype(v)>;
    const char* type = std::is_same_v<V, bool>             ? "?"
                       : std::is_floating_point_v<V>        ? "f8"
                       : std::is_integral_v<V>              ? "i8"
                                                            : "O";
    columns.append(pybind11::make_tuple(name, type));
  });
  return pybind11::tuple(columns);
}

// One direction's diagram (birth, death, birth_triangle, death_tetrahedron, status arrays and
// the counts) and its ranked cages.
pybind11::dict direction_cages_dict(const DirectionCages& d);

// One direction's verified cages (u-, u+, the escape path as (x, y, theta) rows, ...).
pybind11::dict verified_direction_dict(const VerifiedDirection& d);

}  // namespace ebcs::python
