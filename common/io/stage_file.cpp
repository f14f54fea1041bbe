#include "common/io/stage_file.h"

#include "common/io/atomic_output.h"
#include "common/io/provenance.h"
#include "common/lift/lift.h"
#include "common/util/errors.h"

namespace ebcs {

void write_stage_file(const std::string& path, const char* format, int64_t version,
                      const std::string& tool, int64_t threads,
                      const std::map<std::string, std::string>& provenance_parameters,
                      const std::map<std::string, double>& timings,
                      const std::function<void(h5::File&)>& body) {
  AtomicOutput out(path);
  try {
    h5::File f = h5::File::create(out.temp_path());
    f.set_format(format, version);
    body(f);
    write_provenance(f, tool, threads, provenance_parameters);
    write_timings(f, timings);
    f.mark_complete();
    f.close();
  } catch (const std::runtime_error& e) {
    // HDF5's messages name the temporary file; a person looks for the output they asked for.
    const std::string m = e.what(), temp = out.temp_path();
    if (m.compare(0, temp.size(), temp) != 0 || dynamic_cast<const InputError*>(&e)) throw;
    throw std::runtime_error(path + m.substr(temp.size()));
  }
  out.commit();
}

void require_rows(const std::string& path, const std::string& what, size_t got, size_t want) {
  if (got != want)
    throw InputError(path + ": dataset '" + what + "' has " + std::to_string(got) +
                     " rows, expected " + std::to_string(want));
}

const ValueCheck& ValueCheck::poses(const std::string& name, const std::vector<double>& v) const {
  finite(name, v, 3, 0);
  finite(name, v, 3, 1);
  return each(
      name, v, [](double t) { return t >= 0 && t < kTwoPi; }, "in [0, 2 pi)", 3, 2);
}

std::string ValueCheck::dataset(const std::string& name) const {
  return path_ + ": dataset '" + prefix_ + name + "'";
}

void ValueCheck::fail(const std::string& name, size_t element, size_t cols,
                      const std::string& value, const char* rule) const {
  std::string where = " row " + std::to_string(element / cols);
  if (cols > 1) where += " column " + std::to_string(element % cols);
  throw InvalidValueError(dataset(name) + where + " is " + value + " (must be " + rule + ")");
}

void ValueCheck::fail_attr(const std::string& name, const std::string& value,
                           const char* rule) const {
  throw InvalidValueError(path_ + ": attribute '" + prefix_ + name + "' is " + value +
                          " (must be " + rule + ")");
}

}  // namespace ebcs
