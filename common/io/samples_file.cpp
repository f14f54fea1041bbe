#include "common/io/samples_file.h"

#include "common/util/text.h"
#include "common/io/embedded_geometry.h"
#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/record_columns.h"
#include "common/util/sha256.h"
#include "common/io/stage_file.h"
#include "common/sampling/sample_columns.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <type_traits>
#include "common/util/errors.h"

namespace ebcs {

static void write_sample_columns(const h5::File& f, const SampleSet& s);

std::map<std::string, std::string> sampling_parameter_text(const SampleSet& s) {
  std::map<std::string, std::string> text = {{"samples", std::to_string(s.params.samples)},
          {"seed", std::to_string(s.params.seed)},
          {"nu", exact_text(s.params.nu)},
          {"eps", exact_text(s.params.eps)},
          {"theta_scale_factor", exact_text(s.params.theta_scale_factor)},
          {"theta_scale", exact_text(s.params.theta_scale)},
          {"depth_backend", s.params.depth_backend},
          {"radius_bound", s.params.radius_bound},
          {"rho", exact_text(s.geometry.rho)},
          {"part_sha256", s.geometry.part_sha256},
          {"gripper_sha256", s.geometry.gripper_sha256}};
  if (s.params.refine_rounds > 0) {
    text["refine_rounds"] = std::to_string(s.params.refine_rounds);
    text["refine_first_fraction"] = exact_text(s.params.refine_first_fraction);
  }
  return text;
}

// The arrays' bytes, then the parameter lines, hashed in place (the digest of their
// concatenation, as before, without copying the arrays).
std::string samples_content_sha256(const SampleSet& s) {
  Sha256 h;
  // The hashed columns of the table, in its order: x, y, theta, depth, radius.
  for_each_field(sample_columns(), [&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    if constexpr (std::is_same_v<C, SamplePoseColumns>) {
      for (const std::vector<double>* v : {&(s.*c.x), &(s.*c.y), &(s.*c.theta)})
        h.update(v->data(), v->size() * sizeof(double));
    } else if (c.hashed) {
      const auto& v = s.*c.member;
      h.update(v.data(), v.size() * sizeof(v[0]));
    }
  });
  std::string text;
  for (const auto& [k, v] : sampling_parameter_text(s)) text += k + "=" + v + "\n";
  h.update(text);
  return h.hex();
}

void write_samples(const std::string& path, const SampleSet& s) {
  auto params = sampling_parameter_text(s);
  params["content_sha256"] = samples_content_sha256(s);
  write_stage_file(path, kSamplesFormat, kSamplesFormatVersion, "ebcs-sample", s.threads, params,
                   s.timings, [&](h5::File& f) {
                     write_sample_columns(f, s);

                     write_geometry(f, s.geometry);

                     h5::Group p = f.create_group("parameters");
                     p.set_attr("samples", s.params.samples);
                     p.set_attr("seed",
                                std::to_string(s.params.seed));  // full 64-bit range as text
                     p.set_attr("nu", s.params.nu);
                     p.set_attr("eps", s.params.eps);
                     p.set_attr("theta_scale_factor", s.params.theta_scale_factor);
                     p.set_attr("theta_scale", s.params.theta_scale);
                     p.set_attr("depth_backend", s.params.depth_backend);
                     p.set_attr("radius_bound", s.params.radius_bound);
                     p.set_attr("max_attempts", s.params.max_attempts);
                     p.set_attr("refine_rounds", s.params.refine_rounds);
                     p.set_attr("refine_first_fraction", s.params.refine_first_fraction);

                     if (!s.refinement.samples_per_round.empty()) {
                       const RefinementRecord& r = s.refinement;
                       h5::Group g = f.create_group("refinement");
                       g.write("samples_per_round", r.samples_per_round);
                       g.write("attempts_per_round", r.attempts_per_round);
                       g.write("targets_per_round", r.targets_per_round);
                       g.write("best_energy_per_round", r.best_energy_per_round);
                     }

                     h5::Group st = f.create_group("sampling");
                     st.set_attr("box_xmin", s.box.xmin);
                     st.set_attr("box_ymin", s.box.ymin);
                     st.set_attr("box_xmax", s.box.xmax);
                     st.set_attr("box_ymax", s.box.ymax);
                     st.set_attr("attempts", s.attempts);
                     st.set_attr("acceptance_rate", s.acceptance_rate);
                     st.set_attr("kept", int64_t(s.size()));
                   });
}

// The per-sample columns of the table (sample_columns), in its order.
static void write_sample_columns(const h5::File& f, const SampleSet& s) {
  for_each_field(sample_columns(), [&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    if constexpr (std::is_same_v<C, SamplePoseColumns>) {
      std::vector<double> poses(3 * s.size());
      for (size_t i = 0; i < s.size(); ++i) {
        poses[3 * i] = (s.*c.x)[i];
        poses[3 * i + 1] = (s.*c.y)[i];
        poses[3 * i + 2] = (s.*c.theta)[i];
      }
      f.write(c.name, poses, 3);
    } else {
      const auto& v = s.*c.member;
      using T = typename std::decay_t<decltype(v)>::value_type;
      if (c.zero_when_empty && v.size() != s.size())
        f.write(c.name, std::vector<T>(s.size(), T(0)));
      else
        f.write(c.name, v);
    }
  });
}

// The seed is text (the full 64-bit range); std::stoull alone would take "12abc" or throw
// std::invalid_argument (exit 1) on "abc".
static uint64_t parse_seed(const std::string& path, const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || text[0] < '0' || text[0] > '9' || *end != '\0' || errno == ERANGE)
    throw InvalidValueError(path + ": attribute 'parameters/seed' is '" + text +
                            "' (must be an integer in [0, 2^64))");
  return uint64_t(v);
}

// Every number of the file against the rules of docs/formats.md, so that no later stage
// computes with a NaN pose or a negative radius (which crashed the triangulation).
static void check_samples(const std::string& path, const SampleSet& s,
                          const std::vector<double>& poses) {
  const ValueCheck data(path);
  data.poses("poses", poses);
  // Each column's rule (sample_columns); the attempts' and rounds' rules follow.
  for_each_field(sample_columns(), [&](const auto& c) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, SamplePoseColumns>)
      detail::check_column(data, c.name, c.rule, s.*c.member);
  });
  // Kept samples in increasing attempt index, each below the attempts made.
  data.index("attempt", s.attempt, 0, s.attempts).increasing("attempt", s.attempt);
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  auto finite = [](double v) { return std::isfinite(v); };
  const ValueCheck p(path, "parameters/"), g(path, "geometry/"), st(path, "sampling/");
  p.attr("theta_scale", s.params.theta_scale, positive, "> 0 and finite")
      .attr("theta_scale_factor", s.params.theta_scale_factor, non_negative, "finite and >= 0")
      .attr("nu", s.params.nu, [](double v) { return v > 0 && v <= 1; }, "in (0, 1]")
      .attr("eps", s.params.eps, non_negative, "finite and >= 0")
      .attr("samples", s.params.samples, [](int64_t v) { return v >= 0; }, ">= 0")
      .attr("max_attempts", s.params.max_attempts, [](int64_t v) { return v >= 0; }, ">= 0")
      .attr("refine_rounds", s.params.refine_rounds, [](int64_t v) { return v >= 0; }, ">= 0")
      .attr("refine_first_fraction", s.params.refine_first_fraction,
            [](double v) { return v >= 0 && v <= 1; }, "in [0, 1]");
  // Rounds in order (attempts increase across them), each within the recorded rounds.
  data.index("round", s.round, 0, s.params.refine_rounds + 1);
  for (size_t i = 1; i < s.round.size(); ++i)
    if (s.round[i] < s.round[i - 1])
      data.fail("round", i, 1, std::to_string(s.round[i]),
                (">= row " + std::to_string(i - 1) + "'s " + std::to_string(s.round[i - 1]))
                    .c_str());
  g.attr("rho", s.geometry.rho, positive, "> 0 and finite")
      .attr("rotation_center_x", s.geometry.rotation_center.x, finite, "finite")
      .attr("rotation_center_y", s.geometry.rotation_center.y, finite, "finite");
  st.attr("box_xmin", s.box.xmin, finite, "finite")
      .attr("box_ymin", s.box.ymin, finite, "finite")
      .attr("box_xmax", s.box.xmax, [&](double v) { return std::isfinite(v) && v >= s.box.xmin; },
            "finite and >= box_xmin")
      .attr("box_ymax", s.box.ymax, [&](double v) { return std::isfinite(v) && v >= s.box.ymin; },
            "finite and >= box_ymin")
      .attr("attempts", s.attempts, [&](int64_t v) { return v >= int64_t(s.size()); },
            ">= the kept samples")
      .attr("acceptance_rate", s.acceptance_rate, [](double v) { return v >= 0 && v <= 1; },
            "in [0, 1]");
}

// The per-sample columns of the table: every one with the poses' rows; a zero_when_empty column
// absent from the file (older ebcs versions wrote no "round": all uniform) is all 0. The
// values are checked with the rest (check_samples), so `poses` keeps the file's N x 3 array.
static void read_sample_columns(const h5::File& f, const std::string& path, SampleSet& s,
                                std::vector<double>& poses) {
  size_t n = 0;
  for_each_field(sample_columns(), [&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    if constexpr (std::is_same_v<C, SamplePoseColumns>) {
      poses = f.read_double(c.name, 3);
      n = poses.size() / 3;
      for (auto* v : {&(s.*c.x), &(s.*c.y), &(s.*c.theta)}) v->resize(n);
      for (size_t i = 0; i < n; ++i) {
        (s.*c.x)[i] = poses[3 * i];
        (s.*c.y)[i] = poses[3 * i + 1];
        (s.*c.theta)[i] = poses[3 * i + 2];
      }
    } else {
      auto& v = s.*c.member;
      using T = typename std::decay_t<decltype(v)>::value_type;
      if (c.zero_when_empty && !f.has(c.name)) {
        v.assign(n, T(0));
        return;
      }
      v = detail::read_column<T>(f, c.name, 1);
    }
  });
  for_each_field(sample_columns(), [&](const auto& c) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(c)>, SamplePoseColumns>)
      require_rows(path, c.name, (s.*c.member).size(), n);
  });
}

SampleSet read_samples(const std::string& path) {
  h5::File f = h5::File::open(path, kSamplesFormat, kSamplesFormatVersion);
  SampleSet s;
  std::vector<double> poses;
  read_sample_columns(f, path, s, poses);

  s.geometry = read_geometry(f);

  h5::Group p = f.open_group("parameters");
  s.params.samples = p.attr_int("samples");
  s.params.seed = parse_seed(path, p.attr_string("seed"));
  s.params.nu = p.attr_double("nu");
  s.params.eps = p.attr_double("eps");
  s.params.theta_scale_factor = p.attr_double("theta_scale_factor");
  s.params.theta_scale = p.attr_double("theta_scale");
  s.params.depth_backend = p.attr_string("depth_backend");
  s.params.radius_bound = p.attr_string("radius_bound");
  s.params.max_attempts = p.attr_int("max_attempts");
  if (p.has_attr("refine_rounds")) {
    s.params.refine_rounds = p.attr_int("refine_rounds");
    s.params.refine_first_fraction = p.attr_double("refine_first_fraction");
  }

  if (f.has("refinement")) {
    h5::Group g = f.open_group("refinement");
    RefinementRecord& r = s.refinement;
    r.samples_per_round = g.read_int64("samples_per_round");
    r.attempts_per_round = g.read_int64("attempts_per_round");
    r.targets_per_round = g.read_int64("targets_per_round");
    r.best_energy_per_round = g.read_double("best_energy_per_round");
    const size_t rounds = size_t(std::max<int64_t>(s.params.refine_rounds, 0));
    RowCheck(path, "refinement/", rounds + 1)("samples_per_round", r.samples_per_round.size())(
        "attempts_per_round", r.attempts_per_round.size());
    RowCheck(path, "refinement/", rounds)("targets_per_round", r.targets_per_round.size());
    if (r.best_energy_per_round.size() > rounds)
      require_rows(path, "refinement/best_energy_per_round", r.best_energy_per_round.size(),
                   rounds);
    const ValueCheck rc(path, "refinement/");
    rc.each("samples_per_round", r.samples_per_round, [](int64_t v) { return v >= 0; }, ">= 0")
        .each("attempts_per_round", r.attempts_per_round, [](int64_t v) { return v >= 0; },
              ">= 0")
        .each("targets_per_round", r.targets_per_round, [](int64_t v) { return v >= 0; }, ">= 0")
        .each("best_energy_per_round", r.best_energy_per_round,
              [](double v) { return v == v; }, "a number or +-inf");
  }

  h5::Group st = f.open_group("sampling");
  s.box = {st.attr_double("box_xmin"), st.attr_double("box_ymin"), st.attr_double("box_xmax"),
           st.attr_double("box_ymax")};
  s.attempts = st.attr_int("attempts");
  s.acceptance_rate = st.attr_double("acceptance_rate");
  s.timings = read_timings(f);
  {
    Provenance prov = read_provenance(f);
    s.threads = prov.threads;
    s.ebcs_version = prov.version;
  }
  check_samples(path, s, poses);
  return s;
}

}  // namespace ebcs
