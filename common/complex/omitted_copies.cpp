#include "common/complex/omitted_copies.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ebcs {

namespace {
constexpr double kPointsPerColumn = 32;
constexpr double kTiny = 1e-300;  // a conflict's depth is never reported as 0 (no conflict)
}  // namespace

OmittedCopies::OmittedCopies(const std::vector<std::array<double, 3>>& position,
                             const std::vector<double>& weight, double period)
    : period_(period) {
  const size_t n = position.size();
  double x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  x0_ = y0_ = HUGE_VAL;
  for (size_t i = 0; i < n; ++i) {
    x0_ = std::min(x0_, position[i][0]);
    x1 = std::max(x1, position[i][0]);
    y0_ = std::min(y0_, position[i][1]);
    y1 = std::max(y1, position[i][1]);
    wmax_ = std::max(wmax_, weight[i]);
  }
  if (n == 0) {
    x0_ = y0_ = x1 = y1 = 0;
  }
  // A floor for a degenerate (flat) extent, relative to the geometry so that a scene scaled
  // by any factor gets the same grid.
  double floor = 1e-12 * std::max({x1 - x0_, y1 - y0_, period});
  if (!(floor > 0)) floor = 1;
  const double w = std::max(x1 - x0_, floor), h = std::max(y1 - y0_, floor);
  cell_ = std::sqrt(w * h * kPointsPerColumn / std::max<double>(1, double(n)));
  nx_ = std::clamp(int(std::ceil(w / cell_)), 1, 4096);
  ny_ = std::clamp(int(std::ceil(h / cell_)), 1, 4096);
  cell_ = std::max(w / nx_, h / ny_) * (1 + 1e-12);
  const auto column = [&](size_t i) {
    const int cx = std::min(nx_ - 1, int((position[i][0] - x0_) / cell_));
    const int cy = std::min(ny_ - 1, int((position[i][1] - y0_) / cell_));
    return size_t(cy) * nx_ + cx;
  };
  const size_t nc = size_t(nx_) * ny_;
  column_offset_.assign(nc + 1, 0);
  column_wmax_.assign(nc, 0);
  std::vector<size_t> col(n);
  for (size_t i = 0; i < n; ++i) {
    col[i] = column(i);
    ++column_offset_[col[i] + 1];
    column_wmax_[col[i]] = std::max(column_wmax_[col[i]], weight[i]);
  }
  for (size_t c = 0; c < nc; ++c) column_offset_[c + 1] += column_offset_[c];
  points_.resize(n);
  std::vector<int64_t> cursor(column_offset_.begin(), column_offset_.end() - 1);
  for (size_t i = 0; i < n; ++i)
    points_[cursor[col[i]]++] = {position[i][0], position[i][1], position[i][2], weight[i]};
  for (size_t c = 0; c < nc; ++c)
    std::sort(points_.begin() + column_offset_[c], points_.begin() + column_offset_[c + 1],
              [](const Point& a, const Point& b) { return a.z < b.z; });
}

template <class Visit>
void OmittedCopies::for_each_near_column(const std::array<double, 3>& c, double r2, double reach,
                                         Visit visit) const {
  const double margin_abs = 1e-12 * period_ * period_;
  const int ix0 = std::max(0, int(std::floor((c[0] - reach - x0_) / cell_)));
  const int ix1 = std::min(nx_ - 1, int(std::floor((c[0] + reach - x0_) / cell_)));
  const int iy0 = std::max(0, int(std::floor((c[1] - reach - y0_) / cell_)));
  const int iy1 = std::min(ny_ - 1, int(std::floor((c[1] + reach - y0_) / cell_)));
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double ylo = y0_ + iy * cell_;
    const double dy = std::max({0.0, ylo - c[1], c[1] - (ylo + cell_)});
    for (int ix = ix0; ix <= ix1; ++ix) {
      const size_t col = size_t(iy) * nx_ + ix;
      const double xlo = x0_ + ix * cell_;
      const double dx = std::max({0.0, xlo - c[0], c[0] - (xlo + cell_)});
      const double wc = column_wmax_[col];
      // No point of this column can be within the margin of the sphere.
      if (dx * dx + dy * dy - wc - r2 > 2e-6 * (std::abs(r2) + wc) + margin_abs) continue;
      visit(points_.data() + column_offset_[col], points_.data() + column_offset_[col + 1]);
    }
  }
}

template <class Depth>
double OmittedCopies::scan(const std::array<double, 3>& c, double r2, double reach, double zlo,
                           double zhi, double dz, Depth depth) const {
  if (!(zlo <= zhi)) return 0;
  const double margin_abs = 1e-12 * period_ * period_;
  double deepest = 0;
  for_each_near_column(c, r2, reach, [&](const Point* first, const Point* last) {
    const Point* p =
        std::lower_bound(first, last, zlo, [](const Point& a, double z) { return a.z < z; });
    for (; p != last && p->z <= zhi; ++p) {
      const double ex = p->x - c[0], ey = p->y - c[1], ez = p->z + dz - c[2];
      const double power = ex * ex + ey * ey + ez * ez - p->w - r2;
      if (power <= 2e-6 * (std::abs(r2) + p->w) + margin_abs)
        deepest = std::max(deepest, depth(p->z + dz));
    }
  });
  return deepest;
}

double OmittedCopies::scan_all_shifts(const std::array<double, 3>& c, double r2, double reach,
                                      double a, double b, double lo, double hi) const {
  const double L = period_;
  const double margin_abs = 1e-12 * L * L;
  double deepest = 0;
  for_each_near_column(c, r2, reach, [&](const Point* p, const Point* last) {
    for (; p != last; ++p) {
      // scan()'s test, power <= 2e-6 (|r2| + w) + margin_abs, solved for the z offset ez of
      // a copy: ez^2 <= t. The half-width is widened past its rounding, which can only
      // report more conflicts.
      const double ex = p->x - c[0], ey = p->y - c[1];
      const double t = 2e-6 * (std::abs(r2) + p->w) + margin_abs + p->w + r2 - ex * ex - ey * ey;
      if (t < 0) continue;
      const double half = std::sqrt(t) * (1 + 1e-9) + 1e-12 * L;
      // The lowest and highest conflicting copies p->z + k L.
      const double zl = p->z + std::ceil((c[2] - half - p->z) / L) * L;
      const double zh = p->z + std::floor((c[2] + half - p->z) / L) * L;
      if (zl > zh) continue;
      if (zl <= lo) deepest = std::max(deepest, std::max(a - zl, kTiny));
      if (zh >= hi) deepest = std::max(deepest, std::max(zh - b, kTiny));
    }
  });
  return deepest;
}

double OmittedCopies::conflict_depth(const std::array<double, 3>& c, double r2, double a, double b,
                                     double padding) const {
  const double L = period_, lo = a - padding, hi = b + padding;
  // Every point that can conflict lies within this distance of the centre (any weight <= wmax).
  const double reach = std::sqrt(std::max(r2 + wmax_, 0.0)) * (1 + 1e-6) + 1e-9 * L;
  // A sphere much taller than the period (a tiny part, so a short period, beside a frame
  // point far away) would have scan() visit every period it spans, millions of them: solve
  // for each nearby point's conflicting shifts instead, in one pass.
  if (reach > 4 * L) return scan_all_shifts(c, r2, reach, a, b, lo, hi);
  double deepest = 0;
  // Copies k periods up (z + kL) that the sphere can reach, outside the window. The upper
  // ends are inclusive, so a copy exactly at lo (inside the window) is also tested:
  // conservative.
  const int k0 = int(std::floor((c[2] - reach) / L)), k1 = int(std::floor((c[2] + reach) / L));
  for (int k = k0; k <= k1; ++k) {
    const double zl = std::max(0.0, c[2] - reach - k * L), zh = std::min(L, c[2] + reach - k * L);
    deepest = std::max(deepest, scan(c, r2, reach, zl, std::min(zh, lo - k * L), k * L,
                                     [&](double z) { return std::max(a - z, kTiny); }));
    deepest = std::max(deepest, scan(c, r2, reach, std::max(zl, hi - k * L), zh, k * L,
                                     [&](double z) { return std::max(z - b, kTiny); }));
  }
  return deepest;
}

}  // namespace ebcs
