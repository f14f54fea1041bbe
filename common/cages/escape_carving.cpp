#include "common/cages/escape_carving.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "common/cages/cages.h"
#include "common/collision/simplex_certificate.h"
#include "common/lift/lift.h"
#include "common/persistence/persistence.h"

namespace ebcs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// What carving added to one simplex: its balls, its raised bound (before the min with its
// faces), how often it was carved, and whether a free pose was found where its bound is
// decided (then nothing more can be gained there).
struct Carved {
  std::vector<std::array<double, 3>> centre;
  std::vector<double> radius;
  double raw = -kInf;
  double original = 0;  // the simplex's value before carving
  int carves = 0;
  bool settled = false;
};

// The cover bounds' certifier on the simplex certificate: corners' pair depths, kept for the
// whole carving of one direction. The bounds of a simplex are taken again after each ball and
// meet the same corners (dyadic points computed by one formula, bit for bit the same), and
// neighbouring simplices share corners (their common vertices and edges' dyadic points): at
// 200k samples about 40% of the corners asked for were computed before. A point's depths
// depend on the point alone, so keeping them changes times only. `evaluations` counts the
// distinct corners each carve asks for, as when they were kept for one carve only.
class PairCertifier final : public CoverCertifier {
 public:
  PairCertifier(const CollisionChecker& checker, const RadiusRule& rule, int64_t& evaluations)
      : certificate_(checker, rule.theta_scale, rule.eps), evaluations_(evaluations) {}
  void forget() { asked_.clear(); }
  int32_t evaluate(const std::array<double, 3>& lifted) override {
    const auto [it, fresh] = known_.emplace(lifted, int32_t(depths_.size()));
    if (fresh) {
      depths_.emplace_back();
      certificate_.evaluate(lifted, depths_.back());
    }
    if (asked_.insert(lifted).second) ++evaluations_;
    return it->second;
  }
  bool free(int32_t handle) const override { return depths_[size_t(handle)].empty(); }
  bool certifies(const int32_t* handles, const std::array<double, 3>* corners, int n,
                 double position_error) override {
    const SimplexCertificate::Depths* d[3];
    for (int k = 0; k < n; ++k) d[k] = &depths_[size_t(handles[k])];
    return certificate_.certifies(corners, d, n, position_error);
  }

 private:
  struct PointHash {
    size_t operator()(const std::array<double, 3>& p) const {
      size_t h = 0;
      for (const double x : p) h = h * 1000003u ^ std::hash<double>()(x);
      return h;
    }
  };
  SimplexCertificate certificate_;
  std::vector<SimplexCertificate::Depths> depths_;  // by handle
  std::unordered_map<std::array<double, 3>, int32_t, PointHash> known_;  // point -> handle
  std::unordered_set<std::array<double, 3>, PointHash> asked_;  // by the carve going on
  int64_t& evaluations_;
};

// The triangles of a shortest way (fewest tetrahedra) from tetrahedron `from` to `goal` (the
// outside cell, or a tetrahedron: then the way does not pass through the outside) through
// triangles of value below `below`, in order; empty if there is none (then `reached` gets
// every tetrahedron reachable that way); {-1} if the search visited `limit` tetrahedra first.
// `visited` gets the number of tetrahedra it visited. With `within`, only tetrahedra t with
// (*within)[t] set are entered.
std::vector<int32_t> way_to(const Complex& c, const Filtration& f, int32_t from, int32_t goal,
                            double below, size_t limit, std::vector<int32_t>& reached,
                            size_t& visited, const std::vector<uint8_t>* within = nullptr) {
  std::unordered_map<int32_t, std::pair<int32_t, int32_t>> came;  // tet -> (previous, via)
  std::vector<int32_t> frontier{from}, next_frontier;
  came[from] = {kOutside, -1};
  while (!frontier.empty()) {
    for (const int32_t t : frontier) {
      for (const int32_t tr : c.tetrahedron_triangles[size_t(t)]) {
        if (!(f.value[2][size_t(tr)] < below)) continue;
        const auto& cf = c.triangle_cofaces[size_t(tr)];
        const int32_t o = cf[0] == t ? cf[1] : cf[0];
        if (o == goal) {
          visited = came.size();
          std::vector<int32_t> path{tr};
          for (int32_t u = t; came[u].second >= 0; u = came[u].first) path.push_back(came[u].second);
          std::reverse(path.begin(), path.end());
          return path;
        }
        if (o == kOutside || (within && !(*within)[size_t(o)]) ||
            !came.emplace(o, std::pair<int32_t, int32_t>{t, tr}).second)
          continue;
        if (came.size() >= limit) {
          visited = came.size();
          return {-1};
        }
        next_frontier.push_back(o);
      }
    }
    frontier.swap(next_frontier);
    next_frontier.clear();
  }
  visited = came.size();
  reached.clear();
  for (const auto& [t, unused] : came) reached.push_back(t);
  return {};
}

// Free probes of a triangle (Carver::free_probe): a barycentric grid of step 1/6, 28 points.
// (At 200k samples, 1/3 or 1/2 leaves 15-30% more carves on ways carving cannot cut.)
constexpr int kProbeSteps = 6;

class Carver {
 public:
  Carver(const Complex& c, Filtration& f, const CollisionChecker& checker, const RadiusRule& rule,
         const CarveOptions& o, CarveReport& report)
      : c_(c), f_(f), checker_(checker), rule_(rule), o_(o), report_(report),
        radius_(cover_radii(c)),
        certifier_(checker, rule, report.certificate_evaluations) {
    const auto g = potential_gradient(f.angle_deg, f.force);
    gn_ = std::hypot(g[0], g[1]);
    potential_ = vertex_potentials(c, g);  // as make_filtration has them
    tol_ = rounding_tolerance(f);
  }

  // The lowest potential of the collision-free poses among a barycentric grid of triangle t
  // (kProbeSteps; corners included), +inf if none is free. No lower bound of the potential
  // over its free part, carved or not, can exceed it: it tells where carving is bound to
  // fail (a way it cannot cut there) for the price of a few collision tests, and changes no
  // value. Tested once per triangle.
  double free_probe(size_t t) {
    const auto found = probe_.find(int32_t(t));
    if (found != probe_.end()) return found->second;
    std::array<double, 3> lifted[3];
    double pot[3];
    corners(2, t, lifted, pot);
    const int n = kProbeSteps;
    double lowest = kInf;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double w[3] = {double(i) / n, double(j) / n, double(n - i - j) / n};
        const double p = w[0] * pot[0] + w[1] * pot[1] + w[2] * pot[2];
        if (!(p < lowest)) continue;
        std::array<double, 3> x;
        for (int d = 0; d < 3; ++d)
          x[size_t(d)] = w[0] * lifted[0][size_t(d)] + w[1] * lifted[1][size_t(d)] +
                         w[2] * lifted[2][size_t(d)];
        if (!checker_.in_collision(unlift(x, c_.theta_scale))) lowest = p;
      }
    // The probe's potential is that of a point of the triangle up to rounding: a margin.
    if (lowest != kInf) lowest += tol_;
    probe_.emplace(int32_t(t), lowest);
    return lowest;
  }

  // Carves triangle t and the edges that cap its value; true if its value rose.
  bool carve_triangle_and_edges(size_t t) {
    const double before = f_.value[2][t];
    // Edges first: the triangle's bound need not go above its edges' values (its value is
    // their min), which is where its branch and bound then stops.
    for (const int32_t e : c_.triangle_edges[t])
      if (f_.value[1][size_t(e)] <= before + tol_ && carve(1, size_t(e), t)) raise_edge(size_t(e));
    carve(2, t);
    f_.value[2][t] = triangle_value(t);
    return f_.value[2][t] > before + tol_;
  }

 private:
  // The lifted corners (with their periodic shifts) and vertex potentials of edge (dim 1) or
  // triangle (dim 2) i: the points its bounds and its free probe are taken over.
  void corners(int dim, size_t i, std::array<double, 3>* lifted, double* pot) const {
    for (int k = 0; k <= dim; ++k) {
      const int32_t u = dim == 1 ? c_.edges[i][size_t(k)] : c_.triangles[i][size_t(k)];
      const int shift = dim == 1 ? c_.edge_shift[i][size_t(k)] : c_.triangle_shift[i][size_t(k)];
      lifted[k] = shifted_vertex_position(c_, u, shift);
      pot[k] = potential_[size_t(u)];
    }
  }

  double triangle_value(size_t t) const {
    const auto it = carved_.find(SimplexId::make(2, int64_t(t)));
    double v = it == carved_.end() ? f_.value[2][t] : it->second.raw;
    for (const int32_t e : c_.triangle_edges[t]) v = std::min(v, f_.value[1][size_t(e)]);
    return v;
  }

  // The triangles on edge e (it is carved from triangle t, one of them), found once: walked
  // around the edge (the whole complex's table of them was 12 bytes a triangle beside the
  // persistence that carving holds).
  const std::vector<int32_t>& triangles_on(size_t e, size_t t) {
    auto [it, fresh] = on_edge_.try_emplace(int32_t(e));
    if (fresh) it->second = triangles_around_edge(c_, int32_t(e), int32_t(t));
    return it->second;
  }

  // Edge e's raw bound rose: its value and those of the carved triangles on it follow.
  void raise_edge(size_t e) {
    double v = carved_.at(SimplexId::make(1, int64_t(e))).raw;
    for (const int32_t u : c_.edges[e]) v = std::min(v, f_.value[0][size_t(u)]);
    f_.value[1][e] = std::max(f_.value[1][e], v);
    for (const int32_t t : on_edge_.at(int32_t(e)))
      if (carved_.count(SimplexId::make(2, int64_t(t)))) f_.value[2][size_t(t)] = triangle_value(size_t(t));
  }

  // One carve of simplex (dim, i), dim 1 or 2: up to balls_per_carve certified balls where its
  // bound is decided; true if its raw bound rose. An edge is carved from triangle `via` on it.
  bool carve(int dim, size_t i, size_t via = 0) {
    Carved& s = carved_[SimplexId::make(dim, int64_t(i))];
    if (s.carves == 0)  // its filtration value: at most its own bound, so a sound start
      s.raw = s.original = f_.value[size_t(dim)][i];
    if (s.settled || s.carves >= o_.carves_per_simplex) return false;
    // A triangle's value is the min of its bound and its edges' values: no need to go higher.
    double stop_at = kInf;
    if (dim == 2)
      for (const int32_t e : c_.triangle_edges[i]) stop_at = std::min(stop_at, f_.value[1][size_t(e)]);
    if (!(s.raw < stop_at - tol_)) return false;
    ++s.carves;
    const double before = s.raw;
    std::array<double, 3> lifted[3];
    double pot[3];
    corners(dim, i, lifted, pot);
    CoverBalls balls;
    if (dim == 1) {
      const std::vector<int32_t>& on = triangles_on(i, via);
      edge_cover_balls(c_, radius_, on.data(), on.size(), i, balls);
    } else {
      triangle_cover_balls(c_, radius_, i, balls);
    }
    for (size_t k = 0; k < s.radius.size(); ++k) balls.add(s.centre[k], s.radius[k]);
    CoverCertifier* cert = o_.certify ? &certifier_ : nullptr;
    certifier_.forget();
    auto bound = [&](CoverPoint* at) {
      return dim == 1 ? covered_edge_bound(lifted, pot, balls, gn_, at, cert)
                      : covered_triangle_bound(lifted, pot, balls, gn_, stop_at, o_.budget, at, cert);
    };
    for (int b = 0; b < o_.balls_per_carve && balls.count < CoverBalls::kMax; ++b) {
      CoverPoint at;
      s.raw = std::max(s.raw, bound(&at));
      if (!at.found || !(s.raw < stop_at - tol_)) break;
      // The spot already has its ball: the bound is decided by a piece at the subdivision's
      // depth limit whose corners lie in different balls (the spot is its centroid), which
      // another ball there does not change.
      if (std::find(s.centre.begin(), s.centre.end(), at.lifted) != s.centre.end()) break;
      const CertifiedBall ball = certified_ball(checker_, unlift(at.lifted, c_.theta_scale), rule_);
      ++report_.evaluations;
      if (!(ball.radius > 0)) {
        s.settled = true;  // a free pose decides the bound: nothing to subtract there
        break;
      }
      // The ball is centred on the lifted point itself (in the simplex's frame); the pose
      // tested is its unlifted image, the same point up to the period and a few ulps, which
      // the cover bounds' position margin covers.
      balls.add(at.lifted, ball.radius);
      s.centre.push_back(at.lifted);
      s.radius.push_back(ball.radius);
      ++report_.balls;
    }
    if (s.raw < stop_at) s.raw = std::max(s.raw, bound(nullptr));
    return s.raw > before;
  }


 public:
  // rounding_tolerance of the filtration: comparisons of values within it are near-ties that
  // rounding decides (which a scaled scene decides otherwise), so they are taken the way that
  // carves more or, in the queue, by index.
  double tolerance() const { return tol_; }

  // The simplices whose value changed, with their values before.
  std::vector<ChangedValue> changed() const {
    std::vector<ChangedValue> out;
    for (const auto& [id, s] : carved_)
      if (f_.value[size_t(SimplexId::dim(id))][size_t(SimplexId::index(id))] != s.original)
        out.push_back({id, s.original});
    return out;
  }

 private:
  const Complex& c_;
  Filtration& f_;
  const CollisionChecker& checker_;
  const RadiusRule rule_;
  const CarveOptions& o_;
  CarveReport& report_;
  const std::vector<double> radius_;
  std::unordered_map<int32_t, std::vector<int32_t>> on_edge_;  // triangles_on, by edge
  std::vector<double> potential_;
  double gn_ = 0;
  double tol_ = 0;
  std::unordered_map<int64_t, Carved> carved_;
  std::unordered_map<int32_t, double> probe_;
  PairCertifier certifier_;
};

}  // namespace

namespace {

// The search of one direction's cages for their escape passages (carve_escape_passages): the
// state one cage's search keeps (the tetrahedra it visited and at what level, the regions
// found closed, the queue of triangles by value) and the steps it takes.
class EscapeSearch {
 public:
  EscapeSearch(const Complex& c, Filtration& f, const std::vector<double>& escape, Carver& carver,
               const CarveOptions& o, CarveReport& report)
      : c_(c),
        f_(f),
        escape_(escape),
        carver_(carver),
        o_(o),
        report_(report),
        visited_(c.num_tetrahedra(), 0),
        reach_(c.num_tetrahedra(), -kInf),
        closed_(c.num_tetrahedra(), -kInf) {}

  // From the cage's tetrahedron, the lowest triangles first, up to where its component joins
  // the outside: carves the passages at or above its escape level.
  void carve_cage(const Cage& cage);

 private:
  // (value quantized to the tolerance, triangle, value): values that differ by rounding only
  // are popped by index.
  using Entry = std::tuple<double, int32_t, double>;
  Entry entry(double v, int32_t tr) const { return Entry{near_tie_key(v, carver_.tolerance()), tr, v}; }
  void visit(int32_t t, double at);
  void restart(const Cage& cage);
  bool cut_ways(int32_t from, int32_t goal, double below, int ways, int64_t& used,
                const std::vector<uint8_t>* within = nullptr);
  void clear();

  const Complex& c_;
  Filtration& f_;
  const std::vector<double>& escape_;
  Carver& carver_;
  const CarveOptions& o_;
  CarveReport& report_;
  std::vector<uint8_t> visited_;
  // reach_[t]: for a visited t, the highest triangle value on the search's way to it from the
  // cage (the level at which that way lets the cage's component reach t).
  std::vector<double> reach_;
  // closed_[t]: t has no way out through triangles below this (-inf: not known).
  std::vector<double> closed_;
  std::vector<int32_t> visited_list_, closed_list_, reached_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue_;
  int64_t way_budget_ = 0;
};

void EscapeSearch::visit(int32_t t, double at) {
  visited_[size_t(t)] = 1;
  reach_[size_t(t)] = at;
  visited_list_.push_back(t);
  for (const int32_t tr : c_.tetrahedron_triangles[size_t(t)])
    queue_.push(entry(f_.value[2][size_t(tr)], tr));
}

void EscapeSearch::restart(const Cage& cage) {
  for (const int32_t t : visited_list_) visited_[size_t(t)] = 0, reach_[size_t(t)] = -kInf;
  visited_list_.clear();
  queue_ = decltype(queue_)();
  visit(cage.tetrahedron, -kInf);
}

void EscapeSearch::clear() {
  for (const int32_t t : visited_list_) visited_[size_t(t)] = 0, reach_[size_t(t)] = -kInf;
  visited_list_.clear();
  for (const int32_t t : closed_list_) closed_[size_t(t)] = -kInf;
  closed_list_.clear();
}

// Cutting ways: the shortest way from tetrahedron `from` to `goal` through triangles of value
// below `below` (a breadth-first search of the dual graph) is carved, triangle by triangle; if
// that lifts one of them to `below` or more the way is cut, and the next is tried. Returns true
// if no such way is left. Walls of Z that the samples' balls do not seal are crossed by such
// ways below the level, where the bottleneck search alone never carves (the simplex certificate
// can seal them). The searches for ways share one budget of visited tetrahedra per cage, so
// that their cost stays bounded whatever the complex (a search past it counts as a way that
// stands); `reached_` gets the tetrahedra reachable from `from` when none is left.
bool EscapeSearch::cut_ways(int32_t from, int32_t goal, double below, int ways, int64_t& used,
                            const std::vector<uint8_t>* within) {
  for (int way = 0; way < ways; ++way) {
    const int64_t limit = std::min(o_.tetrahedra_per_cage, way_budget_);
    if (limit <= 0) return false;
    size_t seen = 0;
    const std::vector<int32_t> path =
        way_to(c_, f_, from, goal, below, size_t(limit), reached_, seen, within);
    way_budget_ -= int64_t(seen);
    report_.way_tetrahedra += int64_t(seen);
    if (path.empty()) return true;
    if (path[0] < 0) return false;  // the search's limit: take it as open
    bool cut = false;
    for (const int32_t tr : path) {
      if (carver_.free_probe(size_t(tr)) < below) continue;  // carving cannot cut it here
      if (used >= o_.carves_per_cage) return false;
      ++used;
      // Again while it rises: each carve lifts the edges that cap it then.
      while (carver_.carve_triangle_and_edges(size_t(tr)) && f_.value[2][size_t(tr)] < below) {
      }
      if (f_.value[2][size_t(tr)] >= below) {
        cut = true;
        break;
      }
    }
    if (!cut) return false;  // a way that carving keeps
  }
  return false;
}

void EscapeSearch::carve_cage(const Cage& cage) {
  const double level = cage.escape_level;
  way_budget_ = o_.way_tetrahedra_per_cage;
  restart(cage);
  int64_t carves = 0;
  int restarts = 0;
  while (!queue_.empty()) {
    const auto [key, tr, v] = queue_.top();
    queue_.pop();
    const double now = f_.value[2][size_t(tr)];
    if (v != now) {  // raised since it was queued (values only rise)
      queue_.push(entry(now, tr));
      continue;
    }
    const int32_t a = c_.triangle_cofaces[size_t(tr)][0], b = c_.triangle_cofaces[size_t(tr)][1];
    const bool in_a = a != kOutside && visited_[size_t(a)];
    const bool in_b = b != kOutside && visited_[size_t(b)];
    if (in_a && in_b) continue;
    if (v >= level - carver_.tolerance() && v != kInf && carves < o_.carves_per_cage) {
      ++carves;
      if (carver_.carve_triangle_and_edges(size_t(tr))) {
        queue_.push(entry(f_.value[2][size_t(tr)], tr));
        continue;
      }
    }
    const int32_t next = in_a ? b : a, here = in_a ? a : b;
    const double crossing = std::max(level, v);
    // Where the search ends: the outside, or a region that joined the outside below the level
    // (by more than rounding), before carving, whose ways out below the level of this crossing
    // (a way below that one leaves the cage's escape at it) carving cannot all cut. (If it
    // cuts them all, the region is closed, and the search goes on through it.)
    bool end = next == kOutside;
    if (!end && escape_[size_t(next)] < level - carver_.tolerance() &&
        closed_[size_t(next)] < crossing) {
      if (cut_ways(next, kOutside, crossing - carver_.tolerance(), o_.ways_per_region, carves)) {
        for (const int32_t t : reached_) closed_[size_t(t)] = crossing, closed_list_.push_back(t);
      } else {
        end = true;
      }
    }
    // Ways in: the cage's component reaches `here` (the tetrahedron this side of the crossing)
    // at `route`, through the triangles on the search's way to it or any other way below that.
    // Walls of Z may separate the two inside the component as well: if carving cuts every way
    // in below the route's level, this crossing no longer bounds the escape there, and the
    // search starts again from the cage (with the raised values).
    if (end) {
      const double route = std::max(reach_[size_t(here)], v);
      if (restarts < o_.restarts_per_cage && here != cage.tetrahedron && route != kInf &&
          cut_ways(here, cage.tetrahedron, route + carver_.tolerance(), o_.ways_in_per_restart,
                   carves, &visited_)) {
        ++restarts;
        ++report_.restarts;
        restart(cage);
        continue;
      }
      break;
    }
    if (v == kInf || visited_list_.size() >= size_t(o_.tetrahedra_per_cage)) break;
    visit(next, std::max(reach_[size_t(here)], v));
  }
  clear();
}

}  // namespace

CarveReport carve_escape_passages(const Complex& c, Filtration& f, const CollisionChecker& checker,
                                  const RadiusRule& rule, const CarveOptions& o) {
  CarveReport report;
  if (o.cages <= 0) return report;
  // Only cages of a finite escape level are carved (best_cages ranks no other), so the sweep
  // stops before the +inf simplices (PersistencePairs::kFiniteBirth).
  const PersistenceResult pr = union_find_persistence(c, f, PersistencePairs::kFiniteBirth);
  CageOptions co;
  co.min_energy = -kInf;  // carving may lift a cage above the threshold
  co.descend = false;
  co.centroid_tests = o.centroid_tests;
  // The best cages with a finite escape level. A pocket whose bottom is no lower than its rim
  // (energy <= 0, up to rounding) is sampling noise, and there are many of nearly equal
  // energy: carving them would spend the search on whichever the rounding ranks first.
  const std::vector<Cage> best =
      best_cages(c, f, pr, checker, co, size_t(o.cages), rounding_tolerance(f));
  Carver carver(c, f, checker, rule, o, report);
  EscapeSearch search(c, f, pr.voids.escape_level, carver, o, report);
  for (const Cage& cage : best) {
    ++report.cages;
    search.carve_cage(cage);
  }
  const std::vector<ChangedValue> changed = carver.changed();
  report.simplices = int64_t(changed.size());
  reorder_changed(f, changed);
  return report;
}

}  // namespace ebcs
