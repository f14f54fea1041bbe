#include "common/cages/cages.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "common/cages/centroid_tests.h"
#include "common/lift/lift.h"
#include "common/verify/checked_motion.h"
#include "common/verify/descent.h"

namespace ebcs {

const char* pair_status_name(PairStatus s) {
  switch (s) {
    case PairStatus::kCage:
      return "cage";
    case PairStatus::kZeroPersistence:
      return "zero-persistence";
    case PairStatus::kNoFreeCandidate:
      return "no-free-candidate";
    case PairStatus::kBelowMinEnergy:
      return "below-min-energy";
    case PairStatus::kUnreachable:
      return "unreachable";
    case PairStatus::kDuplicatePose:
      return "duplicate-pose";
    case PairStatus::kSameEscape:
      return "same-escape";
  }
  return "?";
}

namespace {
std::array<double, 3> lifted_vertex(const Complex& c, int32_t t, int k) {
  auto p = c.vertex_position[c.tetrahedra[t][k]];
  p[2] += c.tetrahedron_shift[t][k] * c.period;
  return p;
}

// The lowest collision-free pose found in a void's candidate tetrahedra (sorted by centroid
// potential): each tetrahedron's centroid, and from a free centroid a bisection toward each
// lower vertex (a sample, so in collision) for the last free point on that segment, backed
// off a tenth toward the centroid (and checked free again). Every
// point tried lies in its tetrahedron (a convex cell of the void), and all tetrahedra of one
// is connected to the rest of its tetrahedron, so the energy escape_level[t] - P(q) is sound
// for any free point q of t exactly as for its centroid (docs/soundness.md); a lower q only
// tightens it. Candidates are scanned in centroid order, tetrahedra whose lowest vertex is
// not below the best point are skipped, and the scan ends kAfterFirst tetrahedra after the
// first free point (cost bounded per void).
struct FreePose {
  int32_t tetrahedron = -1;
  Pose pose;
  double potential = 0;
};

FreePose lowest_free_pose(const Complex& c, const std::vector<std::pair<double, int32_t>>& cand,
                          const CollisionChecker& checker, const std::array<double, 2>& g,
                          const CentroidTests* centroids) {
  constexpr int kBisections = 10;
  constexpr double kBackOff = 0.9;
  constexpr size_t kAfterFirst = 48;  // tetrahedra examined after the first free one
  FreePose best;
  size_t examined_after = 0;
  for (const auto& [centroid_potential, t] : cand) {
    if (best.tetrahedron >= 0) {
      if (++examined_after > kAfterFirst) break;
    }
    std::array<double, 3> centre = {0, 0, 0}, v[4];
    for (int k = 0; k < 4; ++k) {
      v[k] = lifted_vertex(c, t, k);
      for (int d = 0; d < 3; ++d) centre[size_t(d)] += 0.25 * v[k][size_t(d)];
    }
    // The free part of t lies above its lowest vertex: nothing lower can be found in t.
    double lowest_vertex = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 4; ++k)
      lowest_vertex = std::min(lowest_vertex, g[0] * v[k][0] + g[1] * v[k][1]);
    if (best.tetrahedron >= 0 && !(lowest_vertex < best.potential)) continue;
    const Pose qc = unlift(centre, c.theta_scale);  // tetrahedron_centroid_pose(c, t)
    if (centroids ? centroids->in_collision(t, qc) : checker.in_collision(qc)) continue;
    auto consider = [&](const Pose& q) {
      const double p = g[0] * q.x + g[1] * q.y;
      if (best.tetrahedron < 0 || p < best.potential) best = {t, q, p};
    };
    consider(qc);
    for (int k = 0; k < 4; ++k) {
      if (!(g[0] * v[k][0] + g[1] * v[k][1] < centroid_potential)) continue;
      auto at = [&](double w) {
        std::array<double, 3> x;
        for (int d = 0; d < 3; ++d)
          x[size_t(d)] = centre[size_t(d)] + w * (v[k][size_t(d)] - centre[size_t(d)]);
        return unlift(x, c.theta_scale);
      };
      // The segment's tests are the same in every direction: kept with the centroids'.
      const std::optional<CentroidTests::Segment> kept =
          centroids ? centroids->segment(t, k) : std::nullopt;
      double lo = 0, hi = 1;  // lo: free, hi: the vertex (a sample: in collision)
      if (kept) {
        lo = kept->last_free_1024 / double(1 << kBisections);
      } else {
        for (int it = 0; it < kBisections; ++it) {
          const double mid = 0.5 * (lo + hi);
          (checker.in_collision(at(mid)) ? hi : lo) = mid;
        }
      }
      // Not the contact itself: a pose kBackOff of the way there keeps a little clearance, so
      // that a planner (ebcs-verify) can leave it, at a small cost in potential.
      bool back_off_free = false;
      if (lo > 0) {
        const Pose q = at(kBackOff * lo);
        back_off_free = kept ? kept->back_off_free : !checker.in_collision(q);
        if (back_off_free) consider(q);
      }
      if (centroids && !kept)
        centroids->keep_segment(t, k, {uint16_t(lo * (1 << kBisections)), back_off_free});
    }
  }
  return best;
}
}  // namespace

// The listed cages' poses moved down by certified descent (common/verify/descent.h): each
// pose's component of the free poses below its escape level is the same at the end of the
// path, so escape_level - P stays a lower bound and only rises. The paper energy moves with
// the pose. Pushing: a reachable cage keeps a pose whose corridor is free (the lowest such
// pose of the path among those tried, else its own). Then ranked again.
namespace {
// Steps of the descent as fractions of the pose box's larger side: the first try, and the
// smallest step (and free ball) before it stops.
// Every pose keeps a free ball of kDescentClearance: 4 times ebcs-verify's smallest ball, so
// that its planners can leave the cage pose.
// Segments may pass closer (balls down to kDescentMinBall): the pose the descent starts from
// is often near a contact.
constexpr double kDescentFirstStep = 0.01;
constexpr double kDescentMinStep = 1e-6;
constexpr double kDescentClearance = 4e-5;
constexpr double kDescentMinBall = 1e-8;

// The basin search after the descent (lowest_reachable, common/verify/descent.h): its lattice
// spacing as a fraction of the same side, and the nodes it expands per cage. A pocket of the
// free space beside a lower one keeps the descent out of the lower floor (obj3 in the jaw at
// 12,500 samples: the 359-degree pocket of the best cage, 5.67 against 5.42 for the floor at
// 8 degrees, joined by a passage that a lattice of 0.005 of the side misses and one of 0.001
// finds within 2,000 nodes; 0.871 -> 0.908 of the reference; obj4 in the Barrett needs 5,000).
constexpr double kBasinStep = 0.001;
constexpr int kBasinNodes = 5000;
// ... and at most this much work of the free radii (vertex pairs measured,
// SeparationQuery::work): the reference parts spend 1.6-4.4 million on 5,000 nodes, obj1 cut
// into 8,000 vertices 35 million, so on a part of many vertices the work bounds the search
// (issue 29: stage time within 3x from 100 to 8,000 vertices).
constexpr int64_t kBasinWork = 5000000;
// Cages searched at most (the best after the descent, by energy): obj3's pocket was the
// second's.
constexpr int kBasinCages = 3;
// The search stays below this share of the way from the descent's end up to the escape
// level: strictly below the level, where every pose of its path must be.
constexpr double kBasinCeiling = 0.999;

// What bounds the energy any free pose of void i of pr can get: its tetrahedra outside A (the
// only ones a free pose lies in) have this lowest vertex potential (a free pose of a
// tetrahedron lies above it) and this highest finite escape level (-inf: none finite).
struct VoidReach {
  double lowest = std::numeric_limits<double>::infinity();
  double level = -std::numeric_limits<double>::infinity();
};
VoidReach void_reach(const Complex& c, const VoidStructure& voids, size_t i,
                     const std::array<double, 2>& g) {
  VoidReach r;
  for (int64_t j = voids.void_offsets[i]; j < voids.void_offsets[i + 1]; ++j) {
    const int32_t t = voids.void_tetrahedra[size_t(j)];
    if (c.tetrahedron_in_alpha[size_t(t)]) continue;  // never a candidate
    if (std::isfinite(voids.escape_level[size_t(t)]))
      r.level = std::max(r.level, voids.escape_level[size_t(t)]);
    for (int v = 0; v < 4; ++v) {
      const auto x = lifted_vertex(c, t, v);
      r.lowest = std::min(r.lowest, g[0] * x[0] + g[1] * x[1]);
    }
  }
  return r;
}

void descend_cages(const Complex& c, const CollisionChecker& checker,
                   const std::array<double, 2>& g, double angle_deg, const CageOptions& o,
                   const PersistenceResult& pr, const std::vector<size_t>& live,
                   const std::vector<PersistencePair>& pairs, std::vector<Cage>& cages) {
  if (cages.empty()) return;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const auto& p : c.vertex_position) {
    xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]);
    ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
  }
  const double side = std::max(xmax - xmin, ymax - ymin);
  if (!(side > 0) || !std::isfinite(side)) return;
  MotionOptions mo;
  mo.min_step = kDescentMinBall * side;
  mo.max_evaluations = 200;
  DescentOptions d;
  d.first_step = kDescentFirstStep * side;
  d.min_step = kDescentMinStep * side;
  d.min_clearance = kDescentClearance * side;
  const double a = angle_deg * M_PI / 180.0;
  const Vec2 push{std::cos(a), std::sin(a)};
  auto potential_of = [&](const Pose& q) { return g[0] * q.x + g[1] * q.y; };
  // First every cage's descent; then the basin search for the cages that could still rank
  // first (their bound above the best energy the descents reached), from where their descent
  // ended, and a descent again from the lowest pose it found.
  std::vector<std::vector<Pose>> paths(cages.size());
  tbb::parallel_for(size_t(0), cages.size(), [&](size_t k) {
    const Cage& cg = cages[k];
    if (!std::isfinite(cg.escape_level)) return;  // a complete cage: nothing to gain
    const MotionChecker motion(checker, c.theta_scale, mo);
    paths[k] = certified_descent(motion, cg.pose, g, d);
  });
  if (o.basin_search) {
    double best = -std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, size_t>> reached;  // (-energy after the descent, cage)
    for (size_t k = 0; k < cages.size(); ++k)
      if (!paths[k].empty()) {
        const double e = cages[k].escape_level - potential_of(paths[k].back());
        if (!o.push_reachability || cages[k].reachable) best = std::max(best, e);
        reached.push_back({-e, k});
      }
    // The first kBasinCages of them by that energy, and of those the ones that could still
    // rank first: their escape level less their void's lowest vertex potential above the best.
    std::sort(reached.begin(), reached.end());
    std::vector<uint8_t> search(cages.size(), 0);
    for (size_t r = 0; r < std::min(reached.size(), size_t(kBasinCages)); ++r) {
      const Cage& cg = cages[reached[r].second];
      search[reached[r].second] =
          cg.escape_level - void_reach(c, pr.voids, live[size_t(cg.pair)], g).lowest > best;
    }
    tbb::parallel_for(size_t(0), cages.size(), [&](size_t k) {
      const Cage& cg = cages[k];
      std::vector<Pose>& path = paths[k];
      if (!search[k]) return;
      const MotionChecker motion(checker, c.theta_scale, mo);
      BasinOptions b;
      b.step = kBasinStep * side;
      b.max_nodes = kBasinNodes;
      b.max_work = kBasinWork;
      b.min_clearance = d.min_clearance;
      const double pe = potential_of(path.back());
      b.ceiling = pe + kBasinCeiling * (cg.escape_level - pe);
      const std::vector<Pose> up = lowest_reachable(motion, path.back(), g, b);
      if (up.size() < 2) return;
      path.insert(path.end(), up.begin() + 1, up.end());
      const std::vector<Pose> down = certified_descent(motion, path.back(), g, d);
      path.insert(path.end(), down.begin() + 1, down.end());
    });
  }
  tbb::parallel_for(size_t(0), cages.size(), [&](size_t k) {
    Cage& cg = cages[k];
    const std::vector<Pose>& path = paths[k];
    if (path.size() < 2) return;
    size_t pick = path.size() - 1;
    if (o.push_reachability && cg.reachable) {
      // The corridor is checked exactly; try up to 8 poses from the end back to the start.
      const size_t n = path.size() - 1, tries = std::min<size_t>(8, n);
      pick = 0;
      for (size_t t = 0; t < tries; ++t) {
        const size_t i = n - t * n / tries;
        if (checker.corridor_free(path[i], push)) {
          pick = i;
          break;
        }
      }
      if (pick == 0) return;
    }
    const Pose q = path[pick];
    const double potential = potential_of(q);
    if (!(potential < cg.potential)) return;
    cg.paper_energy = pairs[size_t(cg.pair)].birth - potential;  // as extract_cages has it
    cg.pose = q;
    cg.potential = potential;
    cg.escape_energy = cg.escape_level - potential;
  });
  std::sort(cages.begin(), cages.end(), cage_ranks_before);
}
}  // namespace

Pose tetrahedron_centroid_pose(const Complex& c, int32_t t) {
  std::array<double, 3> s = {0, 0, 0};
  for (int k = 0; k < 4; ++k) {
    auto p = lifted_vertex(c, t, k);
    for (int d = 0; d < 3; ++d) s[d] += 0.25 * p[d];
  }
  return unlift(s, c.theta_scale);
}

double tetrahedron_volume(const Complex& c, int32_t t) {
  auto a = lifted_vertex(c, t, 0), b = lifted_vertex(c, t, 1), d = lifted_vertex(c, t, 2),
       e = lifted_vertex(c, t, 3);
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) u[k] = b[k] - a[k], v[k] = d[k] - a[k], w[k] = e[k] - a[k];
  return std::abs(u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
                  u[2] * (v[0] * w[1] - v[1] * w[0])) /
         6.0;
}

bool cage_ranks_before(const Cage& a, const Cage& b) {
  if (a.reachable != b.reachable) return a.reachable;
  if (a.escape_energy != b.escape_energy) return a.escape_energy > b.escape_energy;
  if (a.paper_energy != b.paper_energy) return a.paper_energy > b.paper_energy;
  return a.pair < b.pair;
}

void drop_zero_persistence_pairs(DirectionCages& d) {
  if (d.status.size() != d.pairs.size())
    throw std::invalid_argument("drop_zero_persistence_pairs: status and pairs differ in length");
  std::vector<int32_t> renumber(d.pairs.size(), -1);
  size_t kept = 0;
  for (size_t i = 0; i < d.pairs.size(); ++i) {
    if (!(d.pairs[i].birth > d.pairs[i].death)) {  // zero persistence (also +inf == +inf)
      ++d.zero_persistence_pairs;
      continue;
    }
    renumber[i] = int32_t(kept);
    d.pairs[kept] = d.pairs[i];
    d.status[kept] = d.status[i];
    ++kept;
  }
  d.pairs.resize(kept);
  d.status.resize(kept);
  for (Cage& cg : d.cages) {
    if (cg.pair < 0 || size_t(cg.pair) >= renumber.size() || renumber[size_t(cg.pair)] < 0)
      throw std::invalid_argument("drop_zero_persistence_pairs: a cage of a zero-persistence pair");
    cg.pair = renumber[size_t(cg.pair)];
  }
}

namespace {

void check_void_structure(const Complex& c, const PersistenceResult& pr, const char* who) {
  const auto& voids = pr.voids;
  if (voids.void_offsets.size() != pr.pairs.size() + 1 ||
      voids.escape_level.size() != c.num_tetrahedra() ||
      voids.escape_triangle.size() != c.num_tetrahedra() ||
      voids.caged_component.size() != c.num_tetrahedra())
    throw std::invalid_argument(std::string(who) +
                                ": the persistence engine gave no void structure "
                                "(use the union-find engine)");
}

// Void i of pr (pair i, kept as pair k): its cage at the lowest free pose found, if any, with
// its status (kNoFreeCandidate when none). `cand`: work space.
struct VoidCage {
  bool found = false;
  Cage cage;
  PairStatus status = PairStatus::kNoFreeCandidate;
};
VoidCage void_cage(const Complex& c, const Filtration& f, const PersistenceResult& pr,
                   const CollisionChecker& checker, const CageOptions& o,
                   const std::array<double, 2>& g, size_t i, size_t k,
                   std::vector<std::pair<double, int32_t>>& cand) {
  const auto& voids = pr.voids;
  const PersistencePair& p = pr.pairs[i];
  const int64_t b = voids.void_offsets[i], e = voids.void_offsets[i + 1];
  cand.clear();
  for (int64_t j = b; j < e; ++j) {
    int32_t t = voids.void_tetrahedra[j];
    if (c.tetrahedron_in_alpha[t]) continue;  // inside A: in collision
    // The potential of tetrahedron_centroid_pose(c, t), whose x and y are these sums (its
    // theta, wrapped, is not needed here).
    double x = 0, y = 0;
    for (int k = 0; k < 4; ++k) {
      const auto p = lifted_vertex(c, t, k);
      x += 0.25 * p[0], y += 0.25 * p[1];
    }
    cand.push_back({g[0] * x + g[1] * y, t});
  }
  std::sort(cand.begin(), cand.end());
  VoidCage out;
  const FreePose low = lowest_free_pose(c, cand, checker, g, o.centroid_tests);
  if (low.tetrahedron < 0) return out;
  const int32_t t = low.tetrahedron;
  const Pose q = low.pose;
  Cage& cg = out.cage;
  cg.pair = int32_t(k);
  cg.tetrahedron = t;
  cg.pose = q;
  cg.potential = low.potential;
  cg.escape_level = voids.escape_level[t];
  cg.escape_event = voids.escape_triangle[t] >= 0 ? int64_t(voids.escape_triangle[t])
                                                  : -1 - int64_t(voids.caged_component[t]);
  cg.escape_energy = cg.escape_level - low.potential;
  cg.paper_energy = p.birth - low.potential;
  cg.void_tetrahedra = e - b;
  if (o.push_reachability && cg.escape_energy >= o.min_energy) {  // pruned ones need no check
    // The part must get there by a straight translation along the push direction from far
    // ahead of the gripper: the corridor q + t d, t >= 0, at fixed theta, must be
    // collision-free (checked exactly on the swept polygon).
    const double a = f.angle_deg * M_PI / 180.0;
    cg.reachable = checker.corridor_free(q, Vec2{std::cos(a), std::sin(a)});
  }
  out.found = true;
  out.status = !(cg.escape_energy >= o.min_energy) ? PairStatus::kBelowMinEnergy
               : cg.reachable                      ? PairStatus::kCage
                                                   : PairStatus::kUnreachable;
  return out;
}

// The lifted volume of void i of pr (only the listed cages report it).
double void_volume(const Complex& c, const PersistenceResult& pr, size_t i) {
  double volume = 0;
  for (int64_t j = pr.voids.void_offsets[i]; j < pr.voids.void_offsets[i + 1]; ++j)
    volume += tetrahedron_volume(c, pr.voids.void_tetrahedra[size_t(j)]);
  return volume;
}

// The pairs of positive persistence, the voids (as drop_zero_persistence_pairs keeps them, in
// order), by their index in pr.
std::vector<size_t> live_pairs(const PersistenceResult& pr) {
  std::vector<size_t> live;
  for (size_t i = 0; i < pr.pairs.size(); ++i)
    if (pr.pairs[i].birth > pr.pairs[i].death) live.push_back(i);  // not zero (nor inf == inf)
  return live;
}

// One cage per escape event, in rank order (see extract_cages), from `ranked` (sorted by
// cage_ranks_before); status, if given, gets kDuplicatePose and kSameEscape for those left out.
std::vector<Cage> one_per_escape(const Complex& c, const std::vector<Cage>& ranked,
                                 std::vector<PairStatus>* status) {
  std::vector<uint8_t> used(c.num_tetrahedra(), 0);
  std::vector<int64_t> events;
  events.reserve(ranked.size());
  for (const Cage& cg : ranked) events.push_back(cg.escape_event);
  std::sort(events.begin(), events.end());
  events.erase(std::unique(events.begin(), events.end()), events.end());
  std::vector<uint8_t> event_used(events.size(), 0);
  std::vector<Cage> out;
  for (const Cage& cg : ranked) {
    const size_t ev =
        size_t(std::lower_bound(events.begin(), events.end(), cg.escape_event) - events.begin());
    if (used[cg.tetrahedron]) {
      if (status) (*status)[cg.pair] = PairStatus::kDuplicatePose;
      continue;
    }
    used[cg.tetrahedron] = 1;
    if (event_used[ev]) {
      if (status) (*status)[cg.pair] = PairStatus::kSameEscape;
      continue;
    }
    event_used[ev] = 1;
    out.push_back(cg);
  }
  return out;
}

}  // namespace

std::vector<Cage> best_cages(const Complex& c, const Filtration& f, const PersistenceResult& pr,
                             const CollisionChecker& checker, const CageOptions& o, size_t count,
                             double above) {
  if (o.push_reachability)
    throw std::invalid_argument("best_cages: ranks by escape energy alone (no push reachability)");
  check_void_structure(c, pr, "best_cages");
  const auto g = potential_gradient(f.angle_deg, f.force);
  const auto& voids = pr.voids;
  const std::vector<size_t> live = live_pairs(pr);
  // Each void's bound on the escape energy of a qualifying cage: its candidates' highest
  // finite escape level less their lowest vertex potential (-inf: no candidate of finite
  // level, never one that qualifies). Cages of an infinite level are left out: they rank
  // before every finite one, but share neither a tetrahedron (a tetrahedron has one level) nor
  // an escape event (a caged component, not a triangle) with one, so they change nothing of
  // the finite ones' listing.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> bound(live.size(), -kInf);
  tbb::parallel_for(size_t(0), live.size(), [&](size_t k) {
    // Only a pose in a tetrahedron of finite escape level can qualify.
    const VoidReach r = void_reach(c, voids, live[k], g);
    if (r.lowest < kInf) bound[k] = r.level - r.lowest;
  });
  std::vector<size_t> order(live.size());
  std::iota(order.begin(), order.end(), size_t(0));
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return bound[a] > bound[b] || (bound[a] == bound[b] && a < b);
  });
  auto qualifies = [&](const Cage& cg) {
    return std::isfinite(cg.escape_level) && cg.escape_energy > above;
  };
  std::vector<Cage> ranked, chosen;
  size_t next = 0, batch = 64;
  while (next < order.size() && bound[order[next]] > -kInf) {
    const size_t end = std::min(order.size(), next + batch);
    std::vector<VoidCage> got(end - next);
    tbb::parallel_for(tbb::blocked_range<size_t>(next, end, 4),
                      [&](const tbb::blocked_range<size_t>& r) {
                        std::vector<std::pair<double, int32_t>> cand;
                        for (size_t j = r.begin(); j != r.end(); ++j)
                          got[j - next] =
                              void_cage(c, f, pr, checker, o, g, live[order[j]], order[j], cand);
                      });
    for (const VoidCage& v : got)
      if (v.found && v.status == PairStatus::kCage) ranked.push_back(v.cage);
    next = end;
    batch *= 2;
    std::sort(ranked.begin(), ranked.end(), cage_ranks_before);
    chosen.clear();
    for (const Cage& cg : one_per_escape(c, ranked, nullptr))
      if (qualifies(cg) && chosen.size() < count) chosen.push_back(cg);
    // No void left can rank before the last one chosen (its energy is at most its bound), or
    // none left can qualify at all.
    const double left = next < order.size() ? bound[order[next]] : -kInf;
    if (chosen.size() == count && left < chosen.back().escape_energy) break;
    if (!(left > above)) break;
  }
  return chosen;
}

DirectionCages extract_cages(const Complex& c, const Filtration& f, const PersistenceResult& pr,
                             const CollisionChecker& checker, const CageOptions& o) {
  DirectionCages out;
  out.angle_deg = f.angle_deg;
  out.force = f.force;
  const size_t np = pr.pairs.size();
  const auto g = potential_gradient(f.angle_deg, f.force);
  check_void_structure(c, pr, "extract_cages");

  // Only pairs with positive persistence are voids; at 200k samples they are a few thousand
  // of about a million pairs, so they are kept (as drop_zero_persistence_pairs would keep
  // them, in order) before any per-void work space is made: a Cage per pair would be 100 MB
  // to allocate and clear for every direction. From here on a pair's index is its index
  // among the kept ones.
  const std::vector<size_t> live = live_pairs(pr);
  out.zero_persistence_pairs = int64_t(np - live.size()) + pr.zero_persistence_pairs;
  out.pairs.reserve(live.size());
  for (size_t i : live) out.pairs.push_back(pr.pairs[i]);
  out.status.assign(live.size(), PairStatus::kZeroPersistence);
  std::vector<Cage> found(live.size());
  std::vector<uint8_t> has(live.size(), 0);
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, live.size(), 16), [&](const tbb::blocked_range<size_t>& r) {
        std::vector<std::pair<double, int32_t>> cand;
        for (size_t k = r.begin(); k != r.end(); ++k) {
          VoidCage v = void_cage(c, f, pr, checker, o, g, live[k], k, cand);
          out.status[k] = v.status;
          if (v.found) found[k] = v.cage, has[k] = 1;
        }
      });
  std::vector<Cage> ranked;
  for (size_t k = 0; k < live.size(); ++k) {
    const PairStatus st = out.status[k];
    if (st == PairStatus::kBelowMinEnergy) {
      out.best_pruned_energy = std::max(out.best_pruned_energy, found[k].escape_energy);
      out.pruned_cages += found[k].escape_energy > 0;
    }
    if (has[k] && (st == PairStatus::kCage || st == PairStatus::kUnreachable))
      ranked.push_back(found[k]);
  }
  std::sort(ranked.begin(), ranked.end(), cage_ranks_before);
  // One cage per escape event. Voids whose poses were in one component when it joined the
  // outside (the same triangle; for complete cages, the same component of the free
  // complement) are one way to cage the part: only the first in rank order is listed, i.e.
  // a reachable one if any, then the largest escape energy (the lowest potential, as the
  // level is the same), then the paper energy and the pair. Nested voids can even pick the
  // same candidate tetrahedron (the same pose): kDuplicatePose; other members of a listed
  // group: kSameEscape. Values are never changed, only rows left out of the ranking.
  out.cages = one_per_escape(c, ranked, &out.status);
  for (Cage& cg : out.cages) cg.void_volume = void_volume(c, pr, live[size_t(cg.pair)]);
  if (o.descend) descend_cages(c, checker, g, f.angle_deg, o, pr, live, out.pairs, out.cages);
  return out;
}

}  // namespace ebcs
