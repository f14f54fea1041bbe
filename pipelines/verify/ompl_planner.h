#pragma once
// OMPL planners for the escape problem (pipelines/verify): SE(2) with bounds a little larger
// than the pose box, theta on the circle; the cost of a path is its highest potential
// (minimax: combineCosts = max, motionCost = the larger end potential, identity = -inf); the
// motion validator is the checked segment (common/verify/checked_motion.h); the goal region
// is "outside the pose box". The returned path is checked again segment by segment.
#include <cstdint>
#include <string>
#include <vector>

#include "common/util/run_observer.h"
#include "common/verify/checked_motion.h"
#include "common/verify/escape.h"

namespace ebcs {

std::vector<std::string> ompl_planner_names();  // rrtstar, prmstar, rrtconnect, rrt

EscapePath plan_ompl(const MotionChecker& motion, const EscapeProblem& problem,
                     const std::string& planner, double time_limit, uint64_t seed,
                     StopToken stop = {});

}  // namespace ebcs
