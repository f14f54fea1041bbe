#pragma once
// The copies that the padded triangulation leaves out, and whether an orthosphere meets one.
//
// The padded triangulation holds the base points (z in [0, period)) and their copies shifted
// by whole periods into [-padding, period + padding). An owned cell is a cell of the periodic
// regular triangulation exactly when no left-out copy has power <= 0 with respect to its
// orthosphere (that copy would then conflict with the cell). A bound on z alone (any point's
// weight is at most the largest) needs a padding about as deep as the largest ball, twice what
// the cells themselves need; this index also uses x and y: base points in columns of a uniform
// grid over (x, y), each column sorted by z and knowing its largest weight, so that a query
// looks only at the few points that could possibly reach the sphere.
//
// Rounding: the orthosphere is computed in doubles, so a copy counts as conflicting when its
// power is within a relative 2e-6 of zero (plus 1e-12 period^2), the same margin as the
// z-only bound had; this can only fail cells that are fine (the padding then grows).
#include <array>
#include <cstdint>
#include <vector>

namespace ebcs {

class OmittedCopies {
 public:
  OmittedCopies(const std::vector<std::array<double, 3>>& position,
                const std::vector<double>& weight, double period);

  double max_weight() const { return wmax_; }

  // A triangulation holding the copies with z in the window [a - padding, b + padding):
  // 0 if no left-out copy has power within the margin of <= 0 with respect to the sphere
  // (centre, r2), else the largest distance by which such a copy lies below a or above b
  // (so the padding must exceed it).
  double conflict_depth(const std::array<double, 3>& centre, double r2, double a, double b,
                        double padding) const;
  // The whole base period: the window [-padding, period + padding).
  double conflict_depth(const std::array<double, 3>& centre, double r2, double padding) const {
    return conflict_depth(centre, r2, 0, period_, padding);
  }

 private:
  struct Point {
    double x, y, z, w;
  };
  // Calls visit(first, last) for the points of every grid column that can hold a point
  // within the conflict margin of sphere (c, r2) (columns within `reach` in x and y).
  template <class Visit>
  void for_each_near_column(const std::array<double, 3>& c, double r2, double reach,
                            Visit visit) const;

  // Points of base z in [zlo, zhi], shifted by dz, that conflict; returns the largest
  // depth(z + dz) over them (or 0).
  template <class Depth>
  double scan(const std::array<double, 3>& c, double r2, double reach, double zlo, double zhi,
              double dz, Depth depth) const;

  // The same answer as conflict_depth's loop over shifts, for spheres spanning many periods:
  // every nearby point, with the range of its shifts that conflict solved for directly.
  double scan_all_shifts(const std::array<double, 3>& c, double r2, double reach, double a,
                         double b, double lo, double hi) const;

  double period_ = 0, wmax_ = 0;
  double x0_ = 0, y0_ = 0, cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int64_t> column_offset_;  // nx * ny + 1
  std::vector<double> column_wmax_;
  std::vector<Point> points_;  // by column, each sorted by z
};

}  // namespace ebcs
