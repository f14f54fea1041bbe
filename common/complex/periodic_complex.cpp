#include "common/complex/periodic_complex.h"

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "common/complex/padded_triangulation.h"
#include "common/complex/periodic_assembly.h"
#include "common/lift/lift.h"
#include "common/util/random.h"
#include "common/util/threads.h"
#include "common/util/timer.h"

namespace ebcs {
namespace {

struct Attempt {
  PaddedTriangulation raw;
  MatchedFaces faces;
};

// Frame: weight-0 points beyond the pose box, periodic like the samples, in two layers.
// Inner layer: a circle a margin outside the box's corners, points about a margin apart
// around it and along z, jittered by a deterministic hash so the set is in general
// position. Outer layer: eight vertical lines at the corners of an octagon around it, which
// form the convex hull. Their hull facets are exactly planar vertical strips (points of two
// lines share x and y exactly, so every quadruple on them is exactly coplanar whatever the
// z rounding of shifted copies), which the triangulation treats consistently period after
// period; a hull made of jittered points would instead be full of slivers whose
// orthospheres reach over whole periods.
// Appends them to `in` and returns how many.
int64_t add_frame_points(PaddedTriangulationInput& in, const BBox& box, double L,
                         const PeriodicComplexOptions& options) {
  const size_t before = in.position.size();
  const double w = box.xmax - box.xmin, h = box.ymax - box.ymin;
  const double m = options.frame_margin_fraction * std::max(w, h);
  const double cxm = 0.5 * (box.xmin + box.xmax), cym = 0.5 * (box.ymin + box.ymax);
  const double R = 0.5 * std::hypot(w, h) + m;
  const int na = std::max(8, int(std::ceil(kTwoPi * R / m)));
  const int nz = std::max(4, int(std::ceil(L / m)));
  const CounterRandom jitter(0x5eed);
  uint64_t counter = 0;
  for (int iz = 0; iz < nz; ++iz) {
    for (int ia = 0; ia < na; ++ia) {
      const uint64_t c = counter++;
      const double rr = R + 0.25 * m * jitter.uniform(c, 0);
      const double a = kTwoPi * (ia + 0.5 * (iz % 2) + 0.2 * jitter.uniform(c, 1)) / na;
      const double z = (iz + 0.5 + 0.4 * (jitter.uniform(c, 2) - 0.5)) * (L / nz);
      in.position.push_back({cxm + rr * std::cos(a), cym + rr * std::sin(a), z});
      in.weight.push_back(0);
    }
  }
  const double R_hull = (R + 1.25 * m) / std::cos(kTwoPi / 16);
  for (int line = 0; line < 8; ++line) {
    const double a = kTwoPi * (line + 0.5) / 8;
    for (int iz = 0; iz < nz; ++iz) {
      const uint64_t c = counter++;
      const double z = (iz + 0.5 + 0.4 * (jitter.uniform(c, 2) - 0.5)) * (L / nz);
      in.position.push_back({cxm + R_hull * std::cos(a), cym + R_hull * std::sin(a), z});
      in.weight.push_back(0);
    }
  }
  return int64_t(in.position.size() - before);
}

// Triangulates `in`, growing the padding until every cell of the base period is consistent
// with its shifted copies (the faces match), and returns that attempt.
Attempt triangulate_with_enough_padding(PaddedTriangulationInput& in, int32_t num_base, double L,
                                        const PeriodicComplexOptions& options,
                                        PeriodicComplexReport& rep) {
  Attempt att;
  double padding = options.initial_padding_fraction * L;
  in.padding = padding;
  Timer ta;
  // Freed as soon as cells are out whose padding suffices, so that the face matching and the
  // assembly reuse its memory (the triangulation and the faces at once were the stage's
  // peak). Should those faces not match, the next attempt triangulates afresh with the wider
  // padding: the regular triangulation of the same points, inserted in other batches.
  auto tri = std::make_unique<PaddedTriangulator>(in);
  for (int attempt = 0;; ++attempt) {
    if (!tri) tri = std::make_unique<PaddedTriangulator>(in);
    att = Attempt();
    att.raw = tri->extract();
    rep.timings["cgal_insert"] = att.raw.insert_seconds;  // all insertions so far
    rep.timings["cgal_alpha_shape"] += att.raw.alpha_seconds;
    rep.timings["cgal_extract"] += att.raw.extract_seconds;
    rep.timings["cgal_extract_vertices"] += att.raw.vertex_seconds;
    rep.padding_attempts = attempt + 1;
    if (att.raw.degenerate) {
      throw std::runtime_error(
          "the theta period is too short for the sample density: a simplex joins a sample to "
          "its own shifted copy (raise --theta-scale or the sample count)");
    }
    if (att.raw.padding_sufficient) {
      tri.reset();
      Timer tf;
      att.faces = match_faces(att.raw.cells, num_base);
      rep.timings["faces"] += tf.seconds();
      if (attempt < options.failed_face_matches_for_tests) att.faces.consistent = false;
      if (att.faces.consistent) break;
    }
    if (padding >= 2 * L)
      throw std::runtime_error(
          "could not build a consistent periodic triangulation even with "
          "two whole copies on each side (" +
          (att.raw.padding_sufficient ? att.faces.problem
                                      : std::to_string(att.raw.cells_failing_padding) +
                                            " cells reach beyond the padding") +
          "); are the samples far too sparse, or the theta period 2 pi s far shorter than "
          "their spacing (a part tiny against the gripper: raise --theta-scale)?");
    // Next padding: how deep the conflicting copies lay, with a margin (cells change when the
    // padding grows, so at least a 1.5x step), capped at two whole periods. Only the copies
    // of the wider band are inserted.
    padding = std::min(std::max(1.5 * padding, 1.1 * att.raw.padding_needed), 2 * L);
    if (tri)
      tri->extend_padding(padding);
    else
      in.padding = padding;
  }
  rep.timings["triangulation"] = ta.seconds();
  rep.padding = padding;
  rep.points_inserted = att.raw.points_inserted;
  return att;
}

// The complex's vertices: present samples in rank order, then the frame (sample index -1). A
// frame point is a free pose, so nothing with a frame vertex is ever in A. Returns each base
// point's vertex (-1: hidden); counts the hidden samples into `rep`.
std::vector<int32_t> add_vertices(const PaddedTriangulationInput& in, const Attempt& att,
                                  const std::vector<int64_t>& rank_to_sample, size_t n,
                                  int32_t num_base, Complex& cx, PeriodicComplexReport& rep) {
  std::vector<int32_t> rank_to_vertex(num_base, -1);
  int64_t present_samples = 0;
  for (int32_t r = 0; r < num_base; ++r) {
    if (!att.raw.base_vertex_present[r]) continue;
    const bool frame = r >= int32_t(n);
    present_samples += !frame;
    rank_to_vertex[r] = int32_t(cx.vertex_position.size());
    cx.vertex_position.push_back(in.position[r]);
    cx.vertex_radius.push_back(std::sqrt(in.weight[r]));
    cx.vertex_sample.push_back(frame ? -1 : rank_to_sample[r]);
    cx.vertex_in_alpha.push_back(frame ? 0 : att.raw.base_vertex_in_alpha[r]);
  }
  rep.hidden_samples = int64_t(n) - present_samples;
  return rank_to_vertex;
}

}  // namespace

Complex build_periodic_complex(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& theta, const std::vector<double>& radius,
                               double theta_scale, const BBox& box,
                               const PeriodicComplexOptions& options,
                               PeriodicComplexReport* report) {
  Timer total;
  PeriodicComplexReport local_report;
  PeriodicComplexReport& rep = report ? *report : local_report;
  const size_t n = x.size();
  if (y.size() != n || theta.size() != n || radius.size() != n)
    throw std::invalid_argument("build_periodic_complex: array lengths differ");
  if (n < 4) throw std::invalid_argument("build_periodic_complex: need at least 4 samples");
  if (n >= (size_t(1) << 30))
    throw std::invalid_argument("build_periodic_complex: too many samples");
  const double L = kTwoPi * theta_scale;

  // Canonical rank: lexicographic lifted position (then sample index), so the complex does
  // not depend on the order of the samples.
  Timer t;
  std::vector<std::array<double, 3>> lifted(n);
  for (size_t i = 0; i < n; ++i) lifted[i] = {x[i], y[i], theta_scale * wrap_theta(theta[i])};
  std::vector<int64_t> rank_to_sample(n);
  std::iota(rank_to_sample.begin(), rank_to_sample.end(), 0);
  tbb::parallel_sort(rank_to_sample.begin(), rank_to_sample.end(), [&](int64_t a, int64_t b) {
    return lifted[a] < lifted[b] || (lifted[a] == lifted[b] && a < b);
  });

  PaddedTriangulationInput in;
  in.period = L;
  in.num_samples = int32_t(n);
  in.slabs = options.slabs != kAutoSlabs ? options.slabs
                                         : int(std::min<size_t>(kMaxAutoSlabs, run_threads()));
  rep.slabs = in.slabs;
  in.position.reserve(n + 4096);
  in.weight.reserve(n + 4096);
  for (size_t r = 0; r < n; ++r) {
    in.position.push_back(lifted[rank_to_sample[r]]);
    double rr = radius[rank_to_sample[r]];
    in.weight.push_back(rr * rr);
  }
  std::vector<std::array<double, 3>>().swap(lifted);  // in.position holds them now

  rep.frame_points = add_frame_points(in, box, L, options);
  const int32_t num_base = int32_t(in.position.size());
  rep.timings["lift"] = t.seconds();

  Attempt att = triangulate_with_enough_padding(in, num_base, L, options, rep);

  Timer tb;
  Complex cx;
  cx.theta_scale = theta_scale;
  cx.period = L;

  const std::vector<int32_t> rank_to_vertex =
      add_vertices(in, att, rank_to_sample, n, num_base, cx, rep);

  assemble_periodic_complex(std::move(att.raw.cells), std::move(att.faces), rank_to_vertex,
                            int32_t(n), cx);
  rep.timings["assemble"] = tb.seconds();

  rep.euler_whole = cx.euler_characteristic();
  rep.timings["total"] = total.seconds();
  return cx;
}

}  // namespace ebcs
