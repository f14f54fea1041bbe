#include "common/io/provenance.h"

#include <unistd.h>

#include <ctime>
#include <stdexcept>

#include "common/util/errors.h"

#ifndef EBCS_VERSION
#error "EBCS_VERSION must be defined by the build (CMake sets it from the project version)"
#endif

namespace ebcs {

std::string utc_now_iso8601() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "unknown";
  return buf;
}

void write_provenance(const h5::Group& parent, const std::string& tool, int64_t threads,
                      const std::map<std::string, std::string>& parameters) {
  h5::Group g = parent.create_group("provenance");
  g.set_attr("tool", tool);
  g.set_attr("version", std::string(EBCS_VERSION));
  g.set_attr("threads", threads);
  g.set_attr("created_utc", utc_now_iso8601());
  g.set_attr("hostname", host_name());
  h5::Group p = g.create_group("parameters");
  for (const auto& [key, value] : parameters) {
    if (key.empty()) throw std::invalid_argument("provenance parameter with an empty name");
    p.set_attr(key, value);
  }
}

Provenance read_provenance(const h5::Group& parent) {
  h5::Group g = parent.open_group("provenance");
  Provenance pr;
  pr.tool = g.attr_string("tool");
  pr.version = g.attr_string("version");
  pr.threads = g.attr_int("threads");
  pr.created_utc = g.attr_string("created_utc");
  pr.hostname = g.attr_string("hostname");
  h5::Group p = g.open_group("parameters");
  for (const std::string& key : p.attr_names()) pr.parameters[key] = p.attr_string(key);
  return pr;
}

void write_timings(const h5::Group& parent, const std::map<std::string, double>& seconds) {
  h5::Group g = parent.create_group("timings");
  for (const auto& [phase, s] : seconds) {
    if (phase.empty()) throw std::invalid_argument("timing phase with an empty name");
    g.set_attr(phase, s);
  }
}

std::map<std::string, double> read_timings(const h5::Group& parent) {
  h5::Group g = parent.open_group("timings");
  std::map<std::string, double> out;
  for (const std::string& phase : g.attr_names()) out[phase] = g.attr_double(phase);
  return out;
}

}  // namespace ebcs
