// ebcs-synthesize's options: their checks (the CLI's messages, before anything is read or
// written), the directions they name and the defaults that follow other options.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/util/errors.h"
#include "pipelines/synthesize/synthesize.h"

namespace ebcs {
namespace {

// Two directions in degrees that are the same direction (360 apart, up to rounding).
bool same_direction(double a, double b) {
  const double d = std::fmod(std::fabs(a - b), 360.0);
  return std::min(d, 360.0 - d) < 1e-9;
}

}  // namespace

void validate_options(const SynthesizeOptions& o) {
  using R = NumberRange;
  if (o.part_file.empty()) throw UsageError("--part is required");
  if (o.gripper_file.empty()) throw UsageError("--gripper is required");
  if (o.out_dir.empty()) throw UsageError("--out is required");
  const bool spaced = o.given.directions || o.given.angle_limit || o.given.center;
  if (o.mode == ForceMode::kGravity) {
    if (!o.angles.empty())
      throw UsageError("--angles is for --mode push; gravity has one direction, --direction");
    if (spaced)
      throw UsageError(
          "--directions, --angle-limit and --center are for --mode push; gravity has "
          "one direction, --direction");
  } else {
    if (o.given.direction)
      throw UsageError(
          "--direction is for --mode gravity; in push mode give --angles, or "
          "--directions with --angle-limit and --center");
    if (!o.angles.empty() && spaced)
      throw UsageError(
          "--angles cannot be combined with --directions, --angle-limit or --center "
          "(--angles lists the directions itself)");
  }
  check_number("--direction", o.direction, R::any());
  check_number("--directions", o.directions, R::at_least(1).integer());
  check_number("--angle-limit", o.angle_limit, R::between(0, 180, true, false));
  check_number("--center", o.center, R::any());
  for (double a : o.angles) check_number("--angles", a, R::any());
  for (size_t i = 0; i < o.angles.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (same_direction(o.angles[i], o.angles[j]))
        throw UsageError("--angles names the same direction twice (" + format_number(o.angles[j]) +
                         " and " + format_number(o.angles[i]) + ")");
  if (o.mode == ForceMode::kPush && o.angles.empty() && o.directions > 1 && o.angle_limit == 0)
    throw UsageError("--directions " + std::to_string(o.directions) +
                     " with --angle-limit 0 names the same direction " +
                     std::to_string(o.directions) +
                     " times; give --directions 1 or a positive --angle-limit");
  check_number("--samples", double(o.samples), R::at_least(1).integer());
  if (o.refine != kAutoRefineRounds) check_number("--refine", o.refine, R::between(0, 64).integer());
  if (o.refine_first_fraction != kAutoRefineFirstFraction)
    check_number("--refine-first-fraction", o.refine_first_fraction, R::between(0, 1, false, true));
  check_number("--nu", o.nu, R::between(0, 1, false, true));
  if (o.eps != kDefaultEps) check_number("--eps", o.eps, R::at_least(0));  // else relative
  check_number("--theta-scale-factor", o.theta_scale_factor, R::at_least(0));
  check_number("--theta-scale", o.theta_scale, R::at_least(0));
  check_number("--force-bound", o.force_bound, R::above(0));
  if (o.min_energy != kDefaultMinEnergy) check_number("--min-energy", o.min_energy, R::at_least(0));
  check_number("--top", o.top, R::at_least(0).integer());
  if (o.rotation_center) {
    check_number("--rotation-center", o.rotation_center->x, R::any());
    check_number("--rotation-center", o.rotation_center->y, R::any());
  }
}

std::vector<double> synthesis_angles(const SynthesizeOptions& o) {
  if (o.mode == ForceMode::kGravity) return {o.direction};
  if (!o.angles.empty()) return o.angles;
  if (o.directions < 1)
    throw UsageError("--directions must be an integer >= 1, got " + std::to_string(o.directions));
  // The sweep (pipelines/sweep/ebcs_sweep/plan.py, push_angles) repeats this arithmetic, in
  // this order, to name the very same doubles.
  if (o.directions == 1) return {o.center};
  std::vector<double> a;
  for (int k = 0; k < o.directions; ++k)
    a.push_back(o.center - o.angle_limit + 2 * o.angle_limit * k / (o.directions - 1));
  return a;
}

SynthesizeOptions resolved_options(const SynthesizeOptions& given) {
  SynthesizeOptions o = given;
  if (o.refine == kAutoRefineRounds) o.refine = default_refine_rounds(o.samples);
  if (o.refine_first_fraction == kAutoRefineFirstFraction)
    o.refine_first_fraction = default_refine_first_fraction(o.samples);
  return o;
}

}  // namespace ebcs
