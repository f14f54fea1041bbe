#pragma once
// The sampling options of every executable that samples (ebcs-sample, ebcs-synthesize), defined
// once: the same flags, ranges, defaults and help. Header-only on CLI11 (common/util/cli.h), so
// that only the executables that include it depend on CLI11, never a library.
#include <string>
#include <vector>

#include "common/collision/certified_radius.h"
#include "common/collision/collision_checker.h"
#include "common/sampling/sampling.h"
#include "common/util/cli.h"

namespace ebcs {

// Where each flag's value goes; rotation_center gets "x,y" as two numbers.
struct SamplingFlags {
  int64_t* samples;
  uint64_t* seed;
  double* nu;
  double* eps;
  double* theta_scale_factor;
  double* theta_scale;
  std::string* depth_backend;
  std::string* radius_bound;
  std::vector<double>* rotation_center;
};

// Points every flag of `o` (an options struct with SamplingOptions' field names) at `o`, with
// `rotation_center` for the "x,y" text.
template <class Options>
SamplingFlags sampling_flags(Options& o, std::vector<double>& rotation_center) {
  return {&o.samples,     &o.seed,          &o.nu,           &o.eps,           &o.theta_scale_factor,
          &o.theta_scale, &o.depth_backend, &o.radius_bound, &rotation_center};
}

inline void add_sampling_options(CLI::App& app, const SamplingFlags& f) {
  number_option(
      app.add_option("--samples,-n", *f.samples, "Kept (colliding) samples to draw")
          ->capture_default_str(),
      NumberRange::at_least(1).integer());
  number_option(app.add_option("--seed", *f.seed, "Random seed")->capture_default_str(),
                NumberRange::at_least(0).integer());
  number_option(
      app.add_option("--nu", *f.nu, "Shrink factor nu of the ball radius")->capture_default_str(),
      NumberRange::between(0, 1, false, true));
  number_option(
      app.add_option("--eps", *f.eps,
                     "Penetration depth tolerance eps subtracted before shrinking, absolute "
                     "(default: relative to the scene, 1e-6 rho + 1e-12 times the largest "
                     "pose-box coordinate)"),
      NumberRange::at_least(0));
  number_option(app.add_option("--theta-scale-factor", *f.theta_scale_factor,
                               "Lifted z = s*theta with s = factor*rho (0: auto, see "
                               "common/lift/lift.h)")
                    ->capture_default_str(),
                NumberRange::at_least(0));
  number_option(app.add_option("--theta-scale", *f.theta_scale,
                               "Absolute theta scale s (overrides the factor)"),
                NumberRange::at_least(0));
  app.add_option("--depth-backend", *f.depth_backend, "Penetration depth: exact or libccd")
      ->capture_default_str()
      ->check(CLI::IsMember(ebcs::depth_backend_names()));
  app.add_option("--radius-bound", *f.radius_bound,
                 "Ball radius bound: support (per-piece rotation bound, tighter) or rho "
                 "(depth / sqrt(1 + rho^2/s^2))")
      ->capture_default_str()
      ->check(CLI::IsMember(ebcs::radius_bound_names()));
  number_option(app.add_option("--rotation-center", *f.rotation_center,
                               "Part rotation centre x,y (default: area centroid)")
                    ->expected(2)
                    ->delimiter(','),
                NumberRange::any());
}

}  // namespace ebcs
