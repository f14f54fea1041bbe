#pragma once
// The filtration order by its definition (a plain comparison sort), for the tests to check
// the implementation against.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/persistence/filtration.h"

namespace ebcs::test {

// Decreasing value, faces (lower dimension) first on ties, then index.
inline std::vector<int64_t> reference_order(const Filtration& f) {
  std::vector<int64_t> ids;
  for (int d = 0; d < 4; ++d)
    for (size_t i = 0; i < f.value[d].size(); ++i) ids.push_back(SimplexId::make(d, int64_t(i)));
  std::sort(ids.begin(), ids.end(), [&](int64_t a, int64_t b) {
    const double va = f.value[SimplexId::dim(a)][size_t(SimplexId::index(a))];
    const double vb = f.value[SimplexId::dim(b)][size_t(SimplexId::index(b))];
    if (va != vb) return va > vb;
    if (SimplexId::dim(a) != SimplexId::dim(b)) return SimplexId::dim(a) < SimplexId::dim(b);
    return SimplexId::index(a) < SimplexId::index(b);
  });
  return ids;
}

}  // namespace ebcs::test
