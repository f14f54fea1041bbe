#pragma once
// The library's records as Python dicts of numbers and numpy arrays, one owner per record:
// what ebcs.synthesize and ebcs.verify return and what the stage file readers return use the
// same conversions (theta in degrees, as cages.csv and summary.json give it).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <vector>

#include "common/cages/cages.h"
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

// One direction's diagram (birth, death, birth_triangle, death_tetrahedron, status arrays and
// the counts) and its ranked cages.
pybind11::dict direction_cages_dict(const DirectionCages& d);

// One direction's verified cages (u-, u+, the escape path as (x, y, theta) rows, ...).
pybind11::dict verified_direction_dict(const VerifiedDirection& d);

}  // namespace ebcs::python
