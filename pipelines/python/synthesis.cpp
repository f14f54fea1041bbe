// ebcs.synthesize and ebcs.verify: the driver and the verifier the executables run, with the
// options as keyword arguments (the CLI's names with '_' for '-'), the GIL released while they
// compute, and Ctrl-C or a progress callback observed at the library's checkpoints.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "common/collision/certified_radius.h"
#include "common/collision/collision_checker.h"
#include "common/util/errors.h"
#include "common/util/json_number.h"
#include "pipelines/python/bindings.h"
#include "pipelines/python/observer.h"
#include "pipelines/python/records.h"
#include "pipelines/synthesize/summary.h"
#include "pipelines/synthesize/synthesize.h"
#include "pipelines/verify/verify.h"

namespace py = pybind11;

namespace ebcs::python {
namespace {

template <class T>
T as(const py::handle& v, const std::string& name) {
  try {
    return v.cast<T>();
  } catch (const py::cast_error&) {
    throw py::type_error(name + ": cannot take " + std::string(py::str(py::type::of(v).attr("__name__"))));
  }
}

// Integer options: a float with an integer value is refused as the CLI refuses "1.5"; True and
// False are not numbers.
int64_t as_integer(const py::handle& v, const std::string& name) {
  if (py::isinstance<py::bool_>(v) || !py::isinstance<py::int_>(v)) {
    if (py::isinstance<py::float_>(v)) {
      const double d = v.cast<double>();
      if (std::isfinite(d) && d == std::floor(d)) return int64_t(d);
      throw UsageError(name + " must be an integer, got " + format_number(d));
    }
    throw py::type_error(name + " must be an integer");
  }
  return v.cast<int64_t>();
}

// The keyword arguments of ebcs.synthesize: name -> how it sets SynthesizeOptions (and which
// option of the CLI it is: the messages name the CLI's flags, as its checks do).
using Setter = std::function<void(SynthesizeOptions&, const py::handle&)>;
const std::map<std::string, Setter>& synthesize_setters() {
  static const std::map<std::string, Setter> table = {
      {"samples", [](auto& o, auto v) { o.samples = as_integer(v, "samples"); }},
      {"seed", [](auto& o, auto v) {
         const int64_t s = as_integer(v, "seed");
         if (s < 0) throw UsageError("--seed must be >= 0, got " + std::to_string(s));
         o.seed = uint64_t(s);
       }},
      {"refine", [](auto& o, auto v) { o.refine = int(as_integer(v, "refine")); }},
      {"refine_first_fraction", [](auto& o, auto v) { o.refine_first_fraction = as<double>(v, "refine_first_fraction"); }},
      {"time_budget", [](auto& o, auto v) { o.time_budget = as<double>(v, "time_budget"); }},
      {"mode", [](auto& o, auto v) { o.mode = parse_force_mode(as<std::string>(v, "mode"), "mode"); }},
      {"direction", [](auto& o, auto v) { o.direction = as<double>(v, "direction"); o.given.direction = true; }},
      {"directions", [](auto& o, auto v) { o.directions = int(as_integer(v, "directions")); o.given.directions = true; }},
      {"angle_limit", [](auto& o, auto v) { o.angle_limit = as<double>(v, "angle_limit"); o.given.angle_limit = true; }},
      {"center", [](auto& o, auto v) { o.center = as<double>(v, "center"); o.given.center = true; }},
      {"angles", [](auto& o, auto v) {
         o.angles = as<std::vector<double>>(v, "angles");
         if (o.angles.empty()) throw UsageError("--angles needs at least one direction");
       }},
      {"force_bound", [](auto& o, auto v) { o.force_bound = as<double>(v, "force_bound"); }},
      {"carve_cages", [](auto& o, auto v) { o.carve_cages = int(as_integer(v, "carve_cages")); }},
      {"min_energy", [](auto& o, auto v) {
         o.min_energy = as<double>(v, "min_energy");
         check_number("--min-energy", o.min_energy, NumberRange::at_least(0));
       }},
      {"engine", [](auto& o, auto v) { o.engine = parse_persistence_engine(as<std::string>(v, "engine")); }},
      {"nu", [](auto& o, auto v) { o.nu = as<double>(v, "nu"); }},
      {"eps", [](auto& o, auto v) {
         o.eps = as<double>(v, "eps");
         check_number("--eps", o.eps, NumberRange::at_least(0));
       }},
      {"theta_scale_factor", [](auto& o, auto v) { o.theta_scale_factor = as<double>(v, "theta_scale_factor"); }},
      {"theta_scale", [](auto& o, auto v) { o.theta_scale = as<double>(v, "theta_scale"); }},
      {"depth_backend", [](auto& o, auto v) { o.depth_backend = as<std::string>(v, "depth_backend"); }},
      {"radius_bound", [](auto& o, auto v) { o.radius_bound = as<std::string>(v, "radius_bound"); }},
      {"rotation_center", [](auto& o, auto v) {
         const auto c = as<std::vector<double>>(v, "rotation_center");
         if (c.size() != 2) throw UsageError("--rotation-center needs 2 numbers, x,y");
         for (double x : c) check_number("--rotation-center", x, NumberRange::any());
         o.rotation_center = Vec2{c[0], c[1]};
       }},
      {"force", [](auto& o, auto v) { o.force = as<bool>(v, "force"); }},
      {"filtration_files", [](auto& o, auto v) { o.filtration_files = as<bool>(v, "filtration_files"); }},
      {"lock", [](auto& o, auto v) { o.lock = parse_lock_mode(as<std::string>(v, "lock")); }},
  };
  return table;
}

// The CLI's value checks that CLI11 does before validate_options (the set of a word option).
void check_words(const SynthesizeOptions& o) {
  // The names from their owners (common/collision): the backends and radius bounds there are.
  auto member = [](const std::string& flag, const std::string& v,
                   const std::vector<std::string>& allowed) {
    std::string list;
    for (const std::string& a : allowed) {
      if (v == a) return;
      list += (list.empty() ? "" : ", ") + a;
    }
    throw UsageError(flag + " must be one of " + list + ", got '" + v + "'");
  };
  member("--depth-backend", o.depth_backend, depth_backend_names());
  member("--radius-bound", o.radius_bound, radius_bound_names());
}

SynthesizeOptions options_from(const std::string& part, const std::string& gripper,
                               const std::string& out, const py::dict& kwargs) {
  SynthesizeOptions o;
  o.part_file = part;
  o.gripper_file = gripper;
  o.out_dir = out;
  const auto& table = synthesize_setters();
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    if (value.is_none()) continue;  // None: the default, as if not given
    const auto it = table.find(name);
    if (it == table.end())
      throw py::type_error("synthesize() got an unexpected keyword argument '" + name + "'");
    it->second(o, value);
  }
  check_words(o);
  o.quiet = false;  // notes and progress go to the observer (observer.h), never to stderr
  return o;
}

py::dict result_dict(const SynthesizeResult& r) {
  py::dict out;
  out["out_dir"] = r.out_dir;
  out["summary_json"] = r.summary_json;
  out["cages_csv"] = cages_csv(r);
  out["table"] = cage_table(r, 5);
  py::list directions;
  for (const DirectionCages& d : r.cages.directions) directions.append(direction_cages_dict(d));
  out["directions"] = directions;
  out["ranking"] = r.ranking;
  out["warnings"] = r.warnings;
  out["timings"] = r.timings;
  out["reused"] = r.reused;
  return out;
}

}  // namespace

void register_synthesis(py::module_& m) {
  // The run's warnings (summary.json's "warnings": fewer samples kept, no cage, ...).
  m.attr("EbcsWarning") = py::reinterpret_steal<py::object>(
      PyErr_NewException("ebcs._ebcs.EbcsWarning", PyExc_UserWarning, nullptr));
  m.def("synthesize_option_names", [] {
        std::vector<std::string> names;
        for (const auto& [k, v] : synthesize_setters()) names.push_back(k);
        return names;
      });
  m.def("synthesize",
        [](const std::string& part, const std::string& gripper, const std::string& out,
           const py::dict& kwargs, py::object progress, bool verbose, int threads) {
          SynthesizeOptions o = options_from(part, gripper, out, kwargs);
          validate_options(o);  // before the GIL goes: the CLI's usage errors, unchanged
          PythonObserver observer(std::move(progress), verbose);
          SynthesizeResult r = run_observed(observer, threads, [&] { return run_synthesis(o); });
          return result_dict(r);
        },
        py::arg("part"), py::arg("gripper"), py::arg("out"), py::arg("options"),
        py::arg("progress") = py::none(), py::arg("verbose") = false, py::arg("threads") = 0);
  m.def("verify_planner_names", &verify_planner_names);
  m.def("verify",
        [](const std::string& run_dir, const std::string& planner, double time_limit,
           int64_t cages, uint64_t seed, bool merge, py::object progress, bool verbose,
           int threads) {
          VerifyOptions vo;
          vo.run_dir = run_dir;
          vo.planner = planner;
          vo.time_limit = time_limit;
          vo.cages = cages;
          vo.seed = seed;
          // Its notes come from the planners' worker threads, which see no observer: quiet
          // unless verbose (then on stderr, as ebcs-verify prints them).
          vo.quiet = !verbose;
          PythonObserver observer(std::move(progress), verbose);
          VerifyResult v = run_observed(observer, threads, [&] {
            VerifyResult r = run_verify(vo);
            if (merge) merge_verify_into_run(run_dir, r);
            return r;
          });
          py::dict out;
          py::list directions;
          for (const VerifiedDirection& d : v.file.directions)
            directions.append(verified_direction_dict(d));
          out["directions"] = directions;
          out["json"] = v.json;
          out["broken"] = v.broken;
          out["table"] = verify_table(v);
          return out;
        },
        py::arg("run_dir"), py::arg("planner") = "lattice", py::arg("time_limit") = 10.0,
        py::arg("cages") = 0, py::arg("seed") = 1, py::arg("merge") = true,
        py::arg("progress") = py::none(), py::arg("verbose") = false, py::arg("threads") = 0);
}

}  // namespace ebcs::python
