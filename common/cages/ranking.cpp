#include "common/cages/ranking.h"

#include <algorithm>
#include <numeric>

namespace ebcs {

bool better_cage(const Cage* a, const Cage* b) {
  if (!a) return false;
  if (!b) return true;
  if (a->reachable != b->reachable) return a->reachable;
  return a->escape_energy > b->escape_energy;
}

const Cage* best_cage(const DirectionCages& d) {
  return d.cages.empty() || !d.cages[0].reachable ? nullptr : &d.cages[0];
}

std::vector<size_t> rank_directions(const std::vector<DirectionCages>& directions) {
  std::vector<size_t> order(directions.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return better_cage(best_cage(directions[a]), best_cage(directions[b]));
  });
  return order;
}

}  // namespace ebcs
