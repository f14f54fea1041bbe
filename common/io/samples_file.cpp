#include "common/io/samples_file.h"

#include "common/util/text.h"
#include "common/io/embedded_geometry.h"
#include "common/io/hdf5_file.h"
#include "common/io/provenance.h"
#include "common/io/sha256.h"
#include "common/io/stage_file.h"

#include <cstdio>
#include "common/util/errors.h"

namespace ebcs {

std::map<std::string, std::string> sampling_parameter_text(const SampleSet& s) {
  return {{"samples", std::to_string(s.params.samples)},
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
}

// The arrays' bytes, then the parameter lines, hashed in place (the digest of their
// concatenation, as before, without copying the arrays).
std::string samples_content_sha256(const SampleSet& s) {
  Sha256 h;
  for (const std::vector<double>* v : {&s.x, &s.y, &s.theta, &s.depth, &s.radius})
    h.update(v->data(), v->size() * sizeof(double));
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
                     std::vector<double> poses(3 * s.size());
                     for (size_t i = 0; i < s.size(); ++i) {
                       poses[3 * i] = s.x[i];
                       poses[3 * i + 1] = s.y[i];
                       poses[3 * i + 2] = s.theta[i];
                     }
                     f.write("poses", poses, 3);
                     f.write("depth", s.depth);
                     f.write("radius", s.radius);
                     f.write("attempt", s.attempt);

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

SampleSet read_samples(const std::string& path) {
  h5::File f = h5::File::open(path, kSamplesFormat, kSamplesFormatVersion);
  SampleSet s;
  std::vector<double> poses = f.read_double("poses", 3);
  size_t n = poses.size() / 3;
  s.x.resize(n);
  s.y.resize(n);
  s.theta.resize(n);
  for (size_t i = 0; i < n; ++i) {
    s.x[i] = poses[3 * i];
    s.y[i] = poses[3 * i + 1];
    s.theta[i] = poses[3 * i + 2];
  }
  s.depth = f.read_double("depth");
  s.radius = f.read_double("radius");
  s.attempt = f.read_int64("attempt");
  RowCheck(path, "", n)("depth", s.depth.size())("radius", s.radius.size())("attempt",
                                                                            s.attempt.size());

  s.geometry = read_geometry(f);

  h5::Group p = f.open_group("parameters");
  s.params.samples = p.attr_int("samples");
  s.params.seed = std::stoull(p.attr_string("seed"));
  s.params.nu = p.attr_double("nu");
  s.params.eps = p.attr_double("eps");
  s.params.theta_scale_factor = p.attr_double("theta_scale_factor");
  s.params.theta_scale = p.attr_double("theta_scale");
  s.params.depth_backend = p.attr_string("depth_backend");
  s.params.radius_bound = p.attr_string("radius_bound");
  s.params.max_attempts = p.attr_int("max_attempts");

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
  if (!(s.params.theta_scale > 0) || !(s.geometry.rho > 0))
    throw InputError(path + ": theta scale and rho must be positive");
  return s;
}

}  // namespace ebcs
