#include "pipelines/synthesize/reuse.h"

#include <filesystem>

#include "common/util/sha256.h"

namespace ebcs {

namespace fs = std::filesystem;

// The sampling parameters this run records (sampling_parameter_text of what it would write).
std::map<std::string, std::string> wanted_sampling_parameters(const Inputs& in,
                                                              const SampleStageOptions& so,
                                                              const SynthesizeOptions& o) {
  SampleSet s;
  s.params.refine_rounds = o.refine;
  s.params.refine_first_fraction = o.refine > 0 ? o.refine_first_fraction : 0;
  s.params.samples = so.samples;
  s.params.seed = so.seed;
  s.params.nu = so.nu;
  s.params.eps = resolve_eps(in.part, in.gripper.box, so);
  s.params.theta_scale_factor = so.theta_scale_factor;
  s.params.theta_scale = resolve_theta_scale(in.part, so);
  s.params.depth_backend = so.depth_backend;
  s.params.radius_bound = so.radius_bound;
  s.geometry.rho = in.part.rho;
  s.geometry.part_sha256 = sha256_hex(in.part.shape.wkt);
  s.geometry.gripper_sha256 = sha256_hex(in.gripper.wkt);
  return sampling_parameter_text(s);
}

bool samples_reusable(const SampleSet& file, const std::map<std::string, std::string>& wanted,
                      int64_t n) {
  return same_version(file.ebcs_version) && sampling_parameter_text(file) == wanted &&
         int64_t(file.size()) == n;
}

bool complex_reusable(const ComplexFile& file, const SampleSet& samples,
                      const std::string& samples_hash, const TriangulateStageOptions& to) {
  auto wanted = sampling_parameter_text(samples);
  for (const auto& [k, v] : triangulation_parameter_text(to)) wanted["triangulation." + k] = v;
  return same_version(file.ebcs_version) && file.samples_content_sha256 == samples_hash &&
         file.parameters == wanted;
}

bool filtration_reusable(const FiltrationFile& file, const std::string& complex_hash, double angle,
                         double force, int carve_cages) {
  return same_version(file.ebcs_version) && file.complex_content_sha256 == complex_hash &&
         file.directions.size() == 1 && file.directions[0].angle_deg == angle &&
         file.directions[0].force == force && file.carve_cages == carve_cages;
}

bool cages_reusable(const CagesFile& file, const std::string& filtration_hash,
                    const std::map<std::string, std::string>& wanted, const std::string& fpath,
                    const std::string& complex_hash) {
  if (!(same_version(file.ebcs_version) && file.filtration_content_sha256 == filtration_hash &&
        file.parameters == wanted && file.directions.size() == 1))
    return false;
  // The recorded filtration hash already ties the cages to this complex, direction and force.
  // The folder's filtration file may be absent (--no-filtration-files: nothing reads it for
  // reused cages), but one that is there must be the same stage, or the folder is mixed.
  if (!fs::exists(fpath)) return true;
  const FiltrationFile header = read_filtration_header(fpath);
  return header.complex_content_sha256 == complex_hash && same_version(header.ebcs_version);
}

}  // namespace ebcs
