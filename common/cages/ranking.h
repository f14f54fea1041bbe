#pragma once
// Ranking across directions, the one rule every tool uses (ebcs-synthesize, the sweep's cell
// summaries through it): a cage is better if it is reachable and the other is not, then if
// its escape energy is higher; a direction is as good as its best reachable cage, and ties
// keep the angle order. Within a direction, cages are ranked by cage_ranks_before
// (cages.h), whose first two keys are these.
#include <cstddef>
#include <vector>

#include "common/cages/cages.h"

namespace ebcs {

// A strictly better than b; nullptr (no cage) is worst.
bool better_cage(const Cage* a, const Cage* b);

// A direction's best cage: its first (cages are ranked reachable first) if reachable, else
// nullptr. Unreachable cages stay listed and marked but never make a direction "best".
const Cage* best_cage(const DirectionCages& direction);

// Direction indices, best first (stable: equal directions keep their order).
std::vector<size_t> rank_directions(const std::vector<DirectionCages>& directions);

}  // namespace ebcs
