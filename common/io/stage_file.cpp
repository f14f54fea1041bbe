#include "common/io/stage_file.h"

#include "common/io/atomic_output.h"
#include "common/io/provenance.h"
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

}  // namespace ebcs
