// OMPL adapter of ebcs-verify (see ompl_planner.h).
#include "pipelines/verify/ompl_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <climits>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <mutex>
#include <sstream>

#include "common/util/timer.h"

namespace ebcs {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Pose to_pose(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), wrap_angle(se2->getYaw())};
}

void set_pose(ob::State* s, const Pose& p) {
  auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x, p.y);
  se2->setYaw(p.theta > M_PI ? p.theta - 2 * M_PI : p.theta);
}

class CheckedMotionValidator : public ob::MotionValidator {
 public:
  CheckedMotionValidator(const ob::SpaceInformationPtr& si, const MotionChecker& mc)
      : ob::MotionValidator(si), mc_(mc) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = mc_.segment_free(to_pose(s1), to_pose(s2));
    if (ok)
      ++valid_;
    else
      ++invalid_;
    return ok;
  }
  // Only the whole segment is ever proved; on failure the last valid point is its start.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last) const override {
    if (checkMotion(s1, s2)) return true;
    if (last.first) si_->copyState(last.first, s1);
    last.second = 0;
    return false;
  }

 private:
  const MotionChecker& mc_;
};

// Minimax: the cost of a path is the largest potential along it, which on each straight
// segment is the larger of its ends' (P is linear in x, y).
class HighestPotentialObjective : public ob::OptimizationObjective {
 public:
  HighestPotentialObjective(const ob::SpaceInformationPtr& si, const EscapeProblem& pb)
      : ob::OptimizationObjective(si), pb_(pb) {
    description_ = "highest potential along the path";
    setCostThreshold(identityCost());  // never satisfied early: use the whole time
  }
  ob::Cost stateCost(const ob::State* s) const override {
    return ob::Cost(pb_.potential(to_pose(s)));
  }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost(std::max(pb_.potential(to_pose(s1)), pb_.potential(to_pose(s2))));
  }
  ob::Cost combineCosts(ob::Cost c1, ob::Cost c2) const override {
    return ob::Cost(std::max(c1.value(), c2.value()));
  }
  ob::Cost identityCost() const override {
    return ob::Cost(-std::numeric_limits<double>::infinity());
  }
  ob::Cost infiniteCost() const override {
    return ob::Cost(std::numeric_limits<double>::infinity());
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return motionCost(s1, s2);
  }

 private:
  const EscapeProblem& pb_;
};

// Outside the pose box (strictly), sampled in the band between it and the state bounds.
class OutsideBoxGoal : public ob::GoalSampleableRegion {
 public:
  OutsideBoxGoal(const ob::SpaceInformationPtr& si, const EscapeProblem& pb, const BBox& outer)
      : ob::GoalSampleableRegion(si), pb_(pb), outer_(outer), sampler_(si->allocStateSampler()) {
    setThreshold(1e-10);  // GoalRegion accepts distanceGoal < threshold
  }
  double distanceGoal(const ob::State* s) const override {
    const Pose p = to_pose(s);
    if (pb_.outside(p)) return 0;
    const BBox& b = pb_.pose_box;
    return std::min({p.x - b.xmin, b.xmax - p.x, p.y - b.ymin, b.ymax - p.y}) + 1e-9;
  }
  void sampleGoal(ob::State* s) const override {
    for (;;) {
      const Pose p{rng_.uniformReal(outer_.xmin, outer_.xmax),
                   rng_.uniformReal(outer_.ymin, outer_.ymax), rng_.uniformReal(0, 2 * M_PI)};
      if (!pb_.outside(p)) continue;
      set_pose(s, p);
      return;
    }
  }
  unsigned int maxSampleCount() const override { return UINT_MAX; }

 private:
  const EscapeProblem& pb_;
  BBox outer_;
  ob::StateSamplerPtr sampler_;
  mutable ompl::RNG rng_;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "rrtstar") return std::make_shared<og::RRTstar>(si);
  if (name == "prmstar") return std::make_shared<og::PRMstar>(si);
  if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "rrt") return std::make_shared<og::RRT>(si);
  throw std::invalid_argument("unknown OMPL planner '" + name + "'");
}

}  // namespace

std::vector<std::string> ompl_planner_names() {
  return {"rrtstar", "prmstar", "rrtconnect", "rrt"};
}

EscapePath plan_ompl(const MotionChecker& mc, const EscapeProblem& pb,
                     const std::string& planner_name, double time_limit, uint64_t seed,
                     StopToken stop) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(std::getenv("EBCS_OMPL_DEBUG") ? ompl::msg::LOG_DEBUG
                                                          : ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(std::max<uint64_t>(seed, 1));
  });
  Timer clock;
  EscapePath out;
  out.planner = planner_name;
  if (pb.outside(pb.start)) {
    out.found = true;
    out.poses = {pb.start};
    out.max_potential = pb.potential(pb.start);
    return out;
  }
  const BBox& b = pb.pose_box;
  const double m = 0.1 * std::max(b.xmax - b.xmin, b.ymax - b.ymin);
  const BBox outer{b.xmin - m, b.ymin - m, b.xmax + m, b.ymax + m};
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, outer.xmin);
  bounds.setHigh(0, outer.xmax);
  bounds.setLow(1, outer.ymin);
  bounds.setHigh(1, outer.ymax);
  space->setBounds(bounds);
  space->setSubspaceWeight(1, mc.theta_scale());  // about the lifted metric
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&mc](const ob::State* s) {
    // Capped at twice the threshold, not at an absolute length: only ">= min_step" is asked,
    // and min_step is relative to the pose box (a cap of 1 failed every state of a scene
    // scaled up 2,000 times).
    return mc.free_radius(to_pose(s), 2 * mc.options().min_step) >= mc.options().min_step;
  });
  si->setMotionValidator(std::make_shared<CheckedMotionValidator>(si, mc));
  si->setup();
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<ob::SE2StateSpace> start(space);
  set_pose(start.get(), pb.start);
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<OutsideBoxGoal>(si, pb, outer));
  pdef->setOptimizationObjective(std::make_shared<HighestPotentialObjective>(si, pb));
  ob::PlannerPtr planner = make_planner(planner_name, si);
  planner->setProblemDefinition(pdef);
  planner->setup();
  // The time limit, or a stop request (common/util/run_observer.h), whichever comes first.
  const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
      ob::timedPlannerTerminationCondition(time_limit),
      ob::PlannerTerminationCondition([stop] { return stop.requested(); })));
  std::ostringstream detail;
  detail << "OMPL " << planner_name << ": " << status.asString();
  if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution()) {
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    std::vector<Pose> poses;
    for (size_t i = 0; i < path->getStateCount(); ++i) poses.push_back(to_pose(path->getState(i)));
    // The start exactly as given (OMPL's yaw in [-pi, pi] rounds it), then every segment again.
    if (!poses.empty()) poses[0] = pb.start;
    if (!poses.empty() && pb.outside(poses.back()) && mc.path_free(poses)) {
      out.found = true;
      out.poses = std::move(poses);
      out.max_potential = path_max_potential(pb, out.poses);
    } else {
      detail << " (the path failed the re-check; discarded)";
    }
  }
  out.seconds = clock.seconds();
  out.detail = detail.str();
  return out;
}

}  // namespace ebcs
