#include "pipelines/python/records.h"

#include <pybind11/stl.h>

#include "common/cages/cage_fields.h"
#include "common/util/json_number.h"
#include "common/verify/verified_cage_fields.h"

namespace py = pybind11;

namespace ebcs::python {
namespace {

py::dict cage_dict(const Cage& c) {
  py::dict r;
  all_fields(cage_fields(), c, DictSink{r});
  return r;
}

py::dict verified_cage_dict(const VerifiedCage& c) {
  py::dict r;
  all_fields(verified_cage_fields(), c, DictSink{r});
  std::vector<std::array<double, 3>> path;
  for (const Pose& p : c.path) path.push_back({p.x, p.y, p.theta});
  r["path"] = rows_array(path);
  return r;
}

}  // namespace

py::dict direction_cages_dict(const DirectionCages& d) {
  py::dict e;
  e["angle_deg"] = d.angle_deg;
  e["force"] = d.force;
  const size_t n = d.pairs.size();
  std::vector<double> birth(n), death(n);
  std::vector<int32_t> birth_triangle(n), death_tetrahedron(n);
  std::vector<uint8_t> status(n);
  for (size_t i = 0; i < n; ++i) {
    birth[i] = d.pairs[i].birth;
    death[i] = d.pairs[i].death;
    birth_triangle[i] = d.pairs[i].birth_triangle;
    death_tetrahedron[i] = d.pairs[i].death_tetrahedron;
    status[i] = uint8_t(d.status[i]);
  }
  e["birth"] = vector_array(birth);
  e["death"] = vector_array(death);
  e["birth_triangle"] = vector_array(birth_triangle);
  e["death_tetrahedron"] = vector_array(death_tetrahedron);
  e["status"] = vector_array(status);
  e["zero_persistence_pairs"] = d.zero_persistence_pairs;
  e["pruned_cages"] = d.pruned_cages;
  e["best_pruned_energy"] = d.best_pruned_energy;
  py::list cages;
  for (const Cage& c : d.cages) cages.append(cage_dict(c));
  e["cages"] = cages;
  return e;
}

py::dict verified_direction_dict(const VerifiedDirection& d) {
  py::dict e;
  e["angle_deg"] = d.angle_deg;
  e["force"] = d.force;
  e["cages_file"] = d.cages_file;
  py::list cages;
  for (const VerifiedCage& c : d.cages) cages.append(verified_cage_dict(c));
  e["cages"] = cages;
  return e;
}

}  // namespace ebcs::python
