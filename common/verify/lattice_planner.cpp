// Lattice minimax planner (see lattice_planner.h).
#include "common/verify/lattice_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "common/util/timer.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Grid {
  double x0 = 0, y0 = 0, h = 1, dth = 1;
  int64_t nx = 1, ny = 1, nt = 1;
  int64_t id(int64_t ix, int64_t iy, int64_t it) const { return (ix * ny + iy) * nt + it; }
  void decode(int64_t id, int64_t& ix, int64_t& iy, int64_t& it) const {
    it = id % nt;
    iy = (id / nt) % ny;
    ix = id / (nt * ny);
  }
  Pose pose(int64_t id) const {
    int64_t ix, iy, it;
    decode(id, ix, iy, it);
    return {x0 + double(ix) * h, y0 + double(iy) * h, double(it) * dth};
  }
  int64_t wrap_t(int64_t it) const { return ((it % nt) + nt) % nt; }
  bool in_xy(int64_t ix, int64_t iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
};

Grid grid_at_level(const Grid& g0, int level) {
  Grid g = g0;
  const int64_t m = int64_t(1) << level;
  g.h = g0.h / double(m);
  g.dth = g0.dth / double(m);
  g.nx = (g0.nx - 1) * m + 1;
  g.ny = (g0.ny - 1) * m + 1;
  g.nt = g0.nt * m;
  return g;
}

struct Node {
  Pose pose;
  double P = 0;
  double key = kInf, len = kInf;
  int32_t parent = -1;
  float radius = -1;  // free radius (capped), -1 unknown
  bool settled = false, goal = false;
  int64_t lattice = -1;  // -1 for a special (a pose of the previous path, or the start)
  int32_t special = -1;
};

struct SearchResult {
  bool found = false, aborted = false;
  std::vector<Pose> path;
  double L = kInf;
  int64_t nodes = 0, popped = 0;
};

class Search {
 public:
  Search(const MotionChecker& mc, const EscapeProblem& pb, const Grid& g,
         const std::vector<Pose>& specials, const std::unordered_set<int64_t>* allowed,
         double target, double deadline_s, const Timer& clock, int64_t max_nodes,
         StopToken stop)
      : mc_(mc),
        pb_(pb),
        g_(g),
        allowed_(allowed),
        target_(target),
        deadline_(deadline_s),
        clock_(clock),
        max_nodes_(max_nodes),
        stop_(stop) {
    const double s = mc.theta_scale();
    edge_ = std::sqrt(2 * g.h * g.h + s * s * g.dth * g.dth);
    cap_ = 3 * edge_ / mc.options().fraction;
    for (size_t i = 0; i < specials.size(); ++i) {
      Node n;
      n.pose = specials[i];
      n.P = pb.potential(n.pose);
      n.special = int32_t(i);
      n.goal = pb.outside(n.pose);
      nodes_.push_back(n);
    }
    nspecial_ = int32_t(specials.size());
    // Links from each special to the lattice nodes around it: a 4 x 4 x 4 block for the start,
    // the 2 x 2 x 2 cell corners for the other poses.
    links_.resize(specials.size());
    for (size_t i = 0; i < specials.size(); ++i) {
      const Pose& p = specials[i];
      const int64_t ix0 = int64_t(std::floor((p.x - g.x0) / g.h));
      const int64_t iy0 = int64_t(std::floor((p.y - g.y0) / g.h));
      const int64_t it0 = int64_t(std::floor(p.theta / g.dth));
      const int lo = i == 0 ? -1 : 0, hi = i == 0 ? 2 : 1;
      for (int a = lo; a <= hi; ++a)
        for (int b = lo; b <= hi; ++b)
          for (int c = lo; c <= hi; ++c) {
            const int64_t ix = ix0 + a, iy = iy0 + b;
            if (!g.in_xy(ix, iy)) continue;
            const int64_t id = g.id(ix, iy, g.wrap_t(it0 + c));
            if (!is_allowed(id)) continue;
            links_[i].push_back(id);
            reverse_[id].push_back(int32_t(i));
          }
    }
  }

  SearchResult run() {
    SearchResult res;
    using Item = std::tuple<double, double, int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
    if (nodes_.empty()) return res;
    nodes_[0].key = nodes_[0].P;
    nodes_[0].len = 0;
    pq.emplace(nodes_[0].key, 0.0, 0);
    std::vector<std::pair<int32_t, bool>> nbrs;  // node, trusted edge
    while (!pq.empty()) {
      auto [k, l, u] = pq.top();
      pq.pop();
      if (nodes_[u].settled || k != nodes_[u].key || l != nodes_[u].len) continue;
      nodes_[u].settled = true;
      ++res.popped;
      if ((res.popped & 255) == 0 &&
          (clock_.seconds() > deadline_ || int64_t(nodes_.size()) > max_nodes_ ||
           stop_.requested())) {
        res.aborted = true;
        break;
      }
      if (nodes_[u].goal) {
        res.found = true;
        res.L = k;
        for (int32_t v = u; v >= 0; v = nodes_[v].parent) res.path.push_back(nodes_[v].pose);
        std::reverse(res.path.begin(), res.path.end());
        break;
      }
      neighbours(u, nbrs);
      for (auto [v, trusted] : nbrs) {
        Node& nv = nodes_[v];
        if (nv.settled || !(nv.P < target_)) continue;
        const double nk = std::max(k, nv.P);
        const double nl = l + lifted_distance(nodes_[u].pose, nv.pose, mc_.theta_scale());
        if (!(nk < nv.key || (nk == nv.key && nl < nv.len))) continue;
        if (!trusted && !mc_.segment_free(nodes_[u].pose, nv.pose, radius(u), radius(v))) continue;
        nv.key = nk;
        nv.len = nl;
        nv.parent = u;
        pq.emplace(nk, nl, v);
      }
    }
    res.nodes = int64_t(nodes_.size());
    return res;
  }

 private:
  bool is_allowed(int64_t id) const { return !allowed_ || allowed_->count(id) > 0; }

  int32_t lattice_node(int64_t id) {
    auto it = index_.find(id);
    if (it != index_.end()) return it->second;
    Node n;
    n.pose = g_.pose(id);
    n.P = pb_.potential(n.pose);
    n.lattice = id;
    n.goal = pb_.outside(n.pose);
    nodes_.push_back(n);
    const int32_t idx = int32_t(nodes_.size() - 1);
    index_.emplace(id, idx);
    return idx;
  }

  double radius(int32_t u) {
    Node& n = nodes_[u];
    if (n.radius < 0)
      n.radius = float(mc_.free_radius(n.pose, cap_) * (1 - 1e-6));  // float rounds down
    return n.radius;
  }

  void neighbours(int32_t u, std::vector<std::pair<int32_t, bool>>& out) {
    out.clear();
    const Node n = nodes_[u];
    if (n.lattice < 0) {
      const int32_t s = n.special;
      if (s > 0) out.push_back({s - 1, true});
      if (s + 1 < nspecial_) out.push_back({s + 1, true});
      for (int64_t id : links_[size_t(s)]) out.push_back({lattice_node(id), false});
      return;
    }
    int64_t ix, iy, it;
    g_.decode(n.lattice, ix, iy, it);
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        if (!g_.in_xy(ix + a, iy + b)) continue;
        for (int c = -1; c <= 1; ++c) {
          if (a == 0 && b == 0 && c == 0) continue;
          const int64_t id = g_.id(ix + a, iy + b, g_.wrap_t(it + c));
          if (!is_allowed(id)) continue;
          out.push_back({lattice_node(id), false});
        }
      }
    auto r = reverse_.find(n.lattice);
    if (r != reverse_.end())
      for (int32_t s : r->second) out.push_back({s, false});
  }

  const MotionChecker& mc_;
  const EscapeProblem& pb_;
  Grid g_;
  const std::unordered_set<int64_t>* allowed_;
  double target_, deadline_;
  const Timer& clock_;
  int64_t max_nodes_;
  StopToken stop_;
  double edge_ = 0, cap_ = 0;
  std::vector<Node> nodes_;
  int32_t nspecial_ = 0;
  std::vector<std::vector<int64_t>> links_;
  std::unordered_map<int64_t, std::vector<int32_t>> reverse_;
  std::unordered_map<int64_t, int32_t> index_;
};

// The windows of a refinement level: around the start and every pose of `path` whose
// potential is within `delta` of L.
std::unordered_set<int64_t> windows(const Grid& g, const EscapeProblem& pb,
                                    const std::vector<Pose>& path, double L, double delta,
                                    int64_t half, size_t max_size) {
  std::unordered_set<int64_t> allowed;
  for (size_t i = 0; i < path.size(); ++i) {
    if (i != 0 && pb.potential(path[i]) < L - delta) continue;
    const Pose& p = path[i];
    const int64_t ix0 = int64_t(std::floor((p.x - g.x0) / g.h));
    const int64_t iy0 = int64_t(std::floor((p.y - g.y0) / g.h));
    const int64_t it0 = int64_t(std::floor(p.theta / g.dth));
    for (int64_t a = -half; a <= half + 1; ++a)
      for (int64_t b = -half; b <= half + 1; ++b) {
        if (!g.in_xy(ix0 + a, iy0 + b)) continue;
        for (int64_t c = -half; c <= half + 1; ++c)
          allowed.insert(g.id(ix0 + a, iy0 + b, g.wrap_t(it0 + c)));
      }
    if (allowed.size() > max_size) break;
  }
  return allowed;
}

}  // namespace

EscapePath plan_lattice(const MotionChecker& mc, const EscapeProblem& pb, const LatticeOptions& o) {
  Timer clock;
  EscapePath out;
  out.planner = "lattice";
  // Level 0: the pose box grown by a few spacings, so that nodes outside it exist all round.
  const BBox& b = pb.pose_box;
  const double side = std::max(b.xmax - b.xmin, b.ymax - b.ymin);
  Grid g0;
  g0.h = side / std::max(4, o.base_cells);
  const double margin = 2.5 * g0.h;
  g0.x0 = b.xmin - margin;
  g0.y0 = b.ymin - margin;
  g0.nx = int64_t(std::ceil((b.xmax - b.xmin + 2 * margin) / g0.h)) + 1;
  g0.ny = int64_t(std::ceil((b.ymax - b.ymin + 2 * margin) / g0.h)) + 1;
  // The start may lie outside the lattice box only if it is outside the pose box (then it is
  // its own goal); theta steps about as long as the x-y spacing in the lifted metric.
  const double s = mc.theta_scale();
  g0.nt = std::clamp<int64_t>(int64_t(std::llround(2 * M_PI * s / g0.h / 4)) * 4, 16, 1024);
  g0.dth = 2 * M_PI / double(g0.nt);

  std::ostringstream detail;
  if (pb.outside(pb.start)) {
    out.found = true;
    out.poses = {pb.start};
    out.max_potential = pb.potential(pb.start);
    out.seconds = clock.seconds();
    out.detail = "start outside the pose box";
    return out;
  }
  int level = 0;
  SearchResult best;
  // "Strictly below the bound found": by a hair relative to the potentials' size (F times the
  // pose box's), not an absolute one, which would ask too much of a scene 1e-9 across.
  const double hair_scale =
      pb.force * std::max(pb.pose_box.xmax - pb.pose_box.xmin, pb.pose_box.ymax - pb.pose_box.ymin);
  // Whole-lattice levels: until one finds a path (up to uniform_levels finer ones), and then
  // finer ones below the bound found while they are cheap (a third of the time at most).
  for (;;) {
    const Grid g = grid_at_level(g0, level);
    const double target = best.found ? best.L - 1e-9 * (hair_scale + std::fabs(best.L)) : kInf;
    const double deadline = best.found ? o.time_limit / 3 : o.time_limit;
    Search search(mc, pb, g, {pb.start}, nullptr, target, deadline, clock, o.max_nodes, o.stop);
    SearchResult r = search.run();
    detail << "level " << level << " (whole lattice, h " << g.h << ", " << g.nt << " theta steps): "
           << (r.found ? "L " + std::to_string(r.L)
                       : std::string(r.aborted    ? "stopped"
                                     : best.found ? "no lower path"
                                                  : "no path"))
           << ", " << r.nodes << " nodes; ";
    if (r.found && (!best.found || r.L < best.L) && mc.path_free(r.path)) best = r;
    if (r.aborted || level >= o.uniform_levels || clock.seconds() > deadline) break;
    // A finer whole lattice has about 8 times the nodes: only while that stays cheap.
    if (best.found && r.nodes * 8 > o.uniform_node_budget) break;
    ++level;
  }
  int stale = 0;
  while (best.found && level < o.max_level && clock.seconds() < o.time_limit &&
         !o.stop.requested()) {
    const Grid prev = grid_at_level(g0, level);
    ++level;
    const Grid g = grid_at_level(g0, level);
    const double delta = pb.force * o.window * prev.h * 1.5;
    const int64_t half = int64_t(std::ceil(o.window * prev.h / g.h));
    const std::unordered_set<int64_t> allowed =
        windows(g, pb, best.path, best.L, delta, half, size_t(o.max_nodes));
    const double target = best.L - 1e-9 * (hair_scale + std::fabs(best.L));
    Search search(mc, pb, g, best.path, &allowed, target, o.time_limit, clock, o.max_nodes,
                  o.stop);
    SearchResult r = search.run();
    detail << "level " << level << " (windows " << allowed.size() << " nodes): "
           << (r.found ? "L " + std::to_string(r.L)
                       : std::string(r.aborted ? "stopped" : "no lower path"))
           << "; ";
    if (r.found && r.L < best.L && mc.path_free(r.path)) {
      best = r;
      stale = 0;
    } else if (r.aborted || ++stale >= 3) {
      break;
    }
  }
  out.found = best.found;
  if (best.found) {
    out.poses = best.path;
    out.max_potential = path_max_potential(pb, best.path);
  }
  out.seconds = clock.seconds();
  out.detail = detail.str();
  return out;
}

}  // namespace ebcs
