#pragma once
// Weighted sample points given by their lifted coordinate, for the complex tests.
#include <vector>

namespace ebcs::test {

// x, y, theta and ball radius, as build_periodic_complex takes them; add() takes the lifted
// z, with theta = z / scale.
struct LiftedPoints {
  double scale = 2.0;
  std::vector<double> x, y, theta, r;
  void add(double px, double py, double z, double rr) {
    x.push_back(px);
    y.push_back(py);
    theta.push_back(z / scale);
    r.push_back(rr);
  }
};

}  // namespace ebcs::test
