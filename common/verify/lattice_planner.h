#pragma once
// The deterministic lattice planner of ebcs-verify: minimax Dijkstra (the priority of a node
// is the largest potential along the best path to it, ties broken by lifted length) over a
// lattice in x, y, theta (theta periodic) whose edges are checked motions, checked lazily
// when they would improve a node. The cage pose is joined to the lattice nodes around it by
// checked segments; any node outside the pose box is a goal.
//
// Refinement: level k halves the spacing of level k - 1 (and doubles the theta steps). A
// level with a path is refined only in windows around the cage and around every pose of the
// current path within a few spacings' potential of its highest one (the passage); the rest of
// the current path is kept as a chain of already checked segments, so the finer search only
// has to find a lower way through the passage. Nodes at or above the current bound are never
// entered, so each level either lowers the bound or finds nothing. It stops at the time limit,
// at max_level, or after three levels without improvement. The first levels cover the whole
// lattice (see uniform_levels), which also finds a lower route the coarse level missed.
#include <cstdint>

#include "common/util/run_observer.h"
#include "common/verify/checked_motion.h"
#include "common/verify/escape.h"

namespace ebcs {

struct LatticeOptions {
  double time_limit = 10;  // seconds, the whole plan
  int base_cells = 64;     // level-0 spacing: the lattice box's longer side / base_cells
  int max_level = 7;       // refinement levels after level 0
  double window = 3;       // window half-size, in spacings of the previous level
  // Whole-lattice levels 1..uniform_levels: tried when level 0 finds no path (a narrow
  // passage), or below the bound found while they take under a third of the time.
  int uniform_levels = 2;
  int64_t uniform_node_budget = 1000000;  // ... and the finer one would stay below this
  int64_t max_nodes = 4000000;            // per search (memory bound: about 100 bytes a node)
  StopToken stop;  // a stop request (common/util/run_observer.h) ends the search as a deadline does
};

EscapePath plan_lattice(const MotionChecker& motion, const EscapeProblem& problem,
                        const LatticeOptions& options = {});

}  // namespace ebcs
