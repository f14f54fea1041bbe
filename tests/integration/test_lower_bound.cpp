// An independent check that no reported escape energy exceeds the true one, on real
// non-convex parts and grippers at small sample counts.
//
// The tool's escape energies must be LOWER bounds of the true escape energy E(q) (docs/design.md).
// This test computes a rigorous UPPER bound U(q) >= E(q) from a fine grid over (x, y, theta),
// independently of the tool's sampling, triangulation and persistence, and asserts
// reported <= U(q). A reported value above U(q) is above the truth: a bug in the tool, never
// a discretisation artefact, because U(q) is the potential along a path that is *proved*
// collision-free:
//
//  - Every grid cell centre c gets a clearance lower bound d(c): the smallest gap between any
//    placed part piece and any gripper piece, each pair's gap taken along the best of its
//    edge normals (a projection is 1-Lipschitz, so a gap along any unit direction is at most
//    the true distance), minus 1e-9 for rounding, floored at 0.
//  - Moving from pose a to pose b along the straight segment in (x, y, theta) moves every part
//    point by at most D(a, b) = |dxy| + rho |dtheta| (rho = the part's largest vertex
//    distance from its rotation centre; dtheta taken the short way round, theta periodic).
//    A point of the segment at fraction s is within s D of a and (1 - s) D of b, so if
//    d(a) + d(b) > D(a, b) every pose of the segment is within clearance of a or of b, and
//    the part (each point displaced by less than the clearance) cannot reach the gripper's
//    interior. Only such *certified* grid edges are used.
//  - A cell whose centre lies outside the box of colliding poses (the gripper box grown by
//    rho) escapes at its own potential: it can slide to infinity perpendicular to the force
//    (P constant), along a ray that misses the gripper's convex box.
//  - P is linear in (x, y), so along a grid path the potential peaks at a vertex: the
//    bottleneck (minimax) level L(c) over certified paths from c to an escaping cell, found by
//    a Kruskal-style union-find sweep in increasing P, is the potential of a real escape path.
//  - The cage pose q is joined to a nearby cell c0 by a certified segment (its own clearance
//    d(q) + d(c0) > D(q, c0)), so U(q) = max(P(q), L(c0)) - P(q) >= E(q), minimised over c0.
// Grid coarseness, narrow passages the grid misses, and obstacles between cell centres can
// therefore only make U(q) larger (weaker), never smaller than the truth: no margin is needed
// beyond floating-point rounding (1e-9 relative). A complete cage ("inf") must have no
// certified escape at all: a finite U(q) under a reported inf is the loudest failure.
//
// For information the test also prints G(q), the same sweep over *uncertified* grid edges
// (adjacent free cell centres): a grid estimate of the truth, which may fall below it where
// the grid jumps over thin obstacles; it is printed, never asserted.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <limits>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "common/collision/collision_checker.h"
#include "common/io/cages_file.h"
#include "common/io/complex_file.h"
#include "common/io/filtration_file.h"
#include "common/persistence/filtration.h"
#include "common/persistence/persistence.h"
#include "pipelines/synthesize/synthesize.h"
#include "stages/persistence/persistence_stage.h"
#include "support/test_support.h"

namespace ebcs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kEdgeDepth = 5;    // grid edges: up to 32 proved sub-segments
constexpr int kLinkDepth = 8;    // cage pose to a grid cell: up to 256 by bisection,
constexpr int kLinkWalk = 2000;  // or walking up to 2000 steps

// Largest gap between convex polygons a and b along the edge normals of either: for any unit
// direction n, min_b n.x - max_a n.x is at most their distance (projection is 1-Lipschitz),
// so this is a lower bound on it (<= 0 when they overlap or touch).
double pair_gap(const ConvexPiece& a, const ConvexPiece& b) {
  double best = -kInf;
  auto scan = [&](const ConvexPiece& p, const ConvexPiece& o) {
    const size_t n = p.vertices.size();
    for (size_t i = 0; i < n; ++i) {
      const Vec2 e = p.vertices[(i + 1) % n] - p.vertices[i];
      const double len = std::hypot(e.x, e.y);
      if (!(len > 0)) continue;
      const Vec2 nrm = {e.y / len, -e.x / len};  // outward for a CCW polygon
      // p's extent along nrm taken over all its vertices, so the bound holds for any unit
      // direction, whatever the orientation of the piece.
      double top = -kInf;
      for (const Vec2& v : p.vertices) top = std::max(top, dot(nrm, v));
      double low = kInf;
      for (const Vec2& v : o.vertices) low = std::min(low, dot(nrm, v));
      best = std::max(best, low - top);
    }
  };
  scan(a, b);
  scan(b, a);
  return best;
}

// Clearance lower bound of the part at q, capped at `cap` (larger values are never needed).
double clearance(const CollisionChecker& cc, const Pose& q, double cap) {
  const std::vector<ConvexPiece> placed = place_pieces(cc.part_pieces(), q);
  double d = cap;
  for (const ConvexPiece& p : placed)
    for (const ConvexPiece& g : cc.gripper_pieces()) {
      const double box_gap = std::max({g.box.xmin - p.box.xmax, p.box.xmin - g.box.xmax,
                                       g.box.ymin - p.box.ymax, p.box.ymin - g.box.ymax});
      if (box_gap >= d) continue;  // the boxes' gap already bounds this pair's distance
      d = std::min(d, pair_gap(p, g));
      if (d <= 0) return 0;
    }
  return std::max(0.0, d - 1e-9);
}

double wrap_dtheta(double a, double b) {
  double d = std::fmod(std::abs(a - b), 2 * M_PI);
  return std::min(d, 2 * M_PI - d);
}

// The pose at fraction s of the straight segment from a to b (theta the short way round).
Pose lerp(const Pose& a, const Pose& b, double s) {
  double dt = std::fmod(b.theta - a.theta, 2 * M_PI);
  if (dt > M_PI) dt -= 2 * M_PI;
  if (dt < -M_PI) dt += 2 * M_PI;
  double t = std::fmod(a.theta + s * dt, 2 * M_PI);
  if (t < 0) t += 2 * M_PI;
  return {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), t};
}

// Proves the straight segment a-b collision-free: d(a) + d(b) > D(a, b) (see the top), else
// bisects and proves both halves, down to `depth` levels (clearance 0 anywhere: not proved).
bool certify(const CollisionChecker& cc, double rho, const Pose& a, double da, const Pose& b,
             double db, int depth, double cap) {
  const double D = std::hypot(b.x - a.x, b.y - a.y) + rho * wrap_dtheta(a.theta, b.theta);
  if (da + db > D * (1 + 1e-9)) return true;
  if (depth == 0 || !(da > 0) || !(db > 0)) return false;
  const Pose m = lerp(a, b, 0.5);
  const double dm = clearance(cc, m, cap);
  return dm > 0 && certify(cc, rho, a, da, m, dm, depth - 1, cap) &&
         certify(cc, rho, m, dm, b, db, depth - 1, cap);
}

// Proves the segment a-b collision-free by walking it from a: at a proved-free point p with
// clearance d(p), the whole stretch within motion distance d(p) of p is free, so step 0.999
// d(p) further, until b's own clearance covers the rest. Suited to a tight start (a cage pose
// touching-close to the gripper) where the clearance grows along the way. Gives up after
// `max_steps`.
bool certify_walk(const CollisionChecker& cc, double rho, const Pose& a, double da, const Pose& b,
                  double db, int max_steps, double cap) {
  const double D = std::hypot(b.x - a.x, b.y - a.y) + rho * wrap_dtheta(a.theta, b.theta);
  if (!(D > 0)) return da > 0 || db > 0;
  double s = 0, d = da;
  for (int step = 0; step < max_steps; ++step) {
    if (!(d > 0)) return false;
    if (d + db > (1 - s) * D * (1 + 1e-9)) return true;  // p's and b's balls cover the rest
    s += 0.999 * d / D;
    if (s >= 1) return true;  // (not reached: the check above already covers it)
    d = clearance(cc, lerp(a, b, s), cap);
  }
  return false;
}

struct GridCheck {
  int nx = 160, ny = 160, nt = 64;
  double x0 = 0, y0 = 0, dx = 0, dy = 0, dt = 0;
  double rho = 0;
  BBox colliding;            // poses outside it cannot collide
  std::vector<float> clear;  // per cell (float is enough: we subtract a margin when used)
  std::vector<uint8_t>
      certified;  // per cell: bit k = the edge to the +x, +y, +theta neighbour is proved free
  std::vector<double> L_cert, L_grid;  // bottleneck escape levels per cell (certified, grid)
  std::array<double, 2> g{0, 0};

  size_t id(int ix, int iy, int it) const { return (size_t(it) * ny + iy) * nx + ix; }
  // The bit of a's stored edges that leads to its neighbour b (0 if b is not a's +x, +y or
  // +theta neighbour).
  uint8_t edge_bit(size_t a, size_t b) const {
    const size_t plane = size_t(nx) * ny;
    const size_t ax = a % nx, ay = a / nx % ny, at = a / plane;
    const size_t bx = b % nx, by = b / nx % ny, bt = b / plane;
    if (bt == at && by == ay && bx == ax + 1) return 1;
    if (bt == at && bx == ax && by == ay + 1) return 2;
    if (bx == ax && by == ay && bt == (at + 1) % size_t(nt)) return 4;
    return 0;
  }
  Pose centre(int ix, int iy, int it) const {
    return {x0 + (ix + 0.5) * dx, y0 + (iy + 0.5) * dy, (it + 0.5) * dt};
  }
  double P(double x, double y) const { return g[0] * x + g[1] * y; }
  bool escapes(int ix, int iy) const {
    const double x = x0 + (ix + 0.5) * dx, y = y0 + (iy + 0.5) * dy;
    return x < colliding.xmin || x > colliding.xmax || y < colliding.ymin || y > colliding.ymax;
  }
  // The clearance value used in certification: the stored float, less a relative margin
  // that covers its rounding from double.
  double cl(size_t i) const { return std::max(0.0, double(clear[i]) * (1 - 1e-6) - 1e-9); }
};

// Kruskal sweep in increasing P: L[c] = the lowest level at which c's component (over edges
// accepted by `edge_ok`) contains an escaping cell; +inf if never.
template <class EdgeOk>
std::vector<double> bottleneck_levels(const GridCheck& G, EdgeOk&& edge_ok) {
  const size_t n = size_t(G.nx) * G.ny * G.nt, sink = n;
  std::vector<int32_t> parent(n + 1, -1);  // no path compression: the chain is the merge tree
  std::vector<int32_t> size(n + 1, 1);
  std::vector<double> join(n + 1, kInf);
  std::vector<uint8_t> has_sink(n + 1, 0), added(n + 1, 0);
  has_sink[sink] = 1;
  added[sink] = 1;
  auto find = [&](size_t a) {
    while (parent[a] >= 0) a = size_t(parent[a]);
    return a;
  };
  auto unite = [&](size_t a, size_t b, double level) {
    a = find(a), b = find(b);
    if (a == b) return;
    if (has_sink[a] != has_sink[b]) join[has_sink[a] ? b : a] = level;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = int32_t(a);
    size[a] += size[b];
    has_sink[a] |= has_sink[b];
  };
  // Columns (ix, iy) in increasing P; all theta cells of a column share it.
  std::vector<int32_t> cols(size_t(G.nx) * G.ny);
  std::iota(cols.begin(), cols.end(), 0);
  auto colP = [&](int32_t c) {
    return G.P(G.x0 + (c % G.nx + 0.5) * G.dx, G.y0 + (c / G.nx + 0.5) * G.dy);
  };
  std::stable_sort(cols.begin(), cols.end(),
                   [&](int32_t a, int32_t b) { return colP(a) < colP(b); });
  const int dxs[6] = {1, -1, 0, 0, 0, 0}, dys[6] = {0, 0, 1, -1, 0, 0},
            dts[6] = {0, 0, 0, 0, 1, -1};
  for (int32_t c : cols) {
    const int ix = c % G.nx, iy = c / G.nx;
    const double level = colP(c);
    for (int it = 0; it < G.nt; ++it) added[G.id(ix, iy, it)] = 1;
    for (int it = 0; it < G.nt; ++it) {
      const size_t a = G.id(ix, iy, it);
      if (G.escapes(ix, iy)) unite(a, sink, level);
      for (int k = 0; k < 6; ++k) {
        const int jx = ix + dxs[k], jy = iy + dys[k], jt = (it + dts[k] + G.nt) % G.nt;
        if (jx < 0 || jy < 0 || jx >= G.nx || jy >= G.ny) continue;
        const size_t b = G.id(jx, jy, jt);
        if (!added[b]) continue;
        const double D = dxs[k] ? G.dx : dys[k] ? G.dy : G.rho * G.dt;
        if (edge_ok(a, b, D)) unite(a, b, level);
      }
    }
  }
  std::vector<double> L(n, kInf);
  tbb::parallel_for(size_t(0), n, [&](size_t c) {
    for (size_t a = c;; a = size_t(parent[a])) {
      if (join[a] < kInf) {
        L[c] = join[a];
        break;
      }
      if (parent[a] < 0) break;
    }
  });
  return L;
}

GridCheck build_grid(const CollisionChecker& cc, double angle_deg, int nx, int ny, int nt) {
  GridCheck G;
  G.nx = nx, G.ny = ny, G.nt = nt;
  G.rho = cc.part_radius();
  BBox gb{kInf, kInf, -kInf, -kInf};
  for (const ConvexPiece& p : cc.gripper_pieces()) {
    gb.xmin = std::min(gb.xmin, p.box.xmin), gb.ymin = std::min(gb.ymin, p.box.ymin);
    gb.xmax = std::max(gb.xmax, p.box.xmax), gb.ymax = std::max(gb.ymax, p.box.ymax);
  }
  G.colliding = {gb.xmin - G.rho, gb.ymin - G.rho, gb.xmax + G.rho, gb.ymax + G.rho};
  // Two cells of margin beyond the colliding box on every side.
  const double w = G.colliding.xmax - G.colliding.xmin, h = G.colliding.ymax - G.colliding.ymin;
  G.dx = w / (nx - 4), G.dy = h / (ny - 4), G.dt = 2 * M_PI / nt;
  G.x0 = G.colliding.xmin - 2 * G.dx, G.y0 = G.colliding.ymin - 2 * G.dy;
  G.g = potential_gradient(angle_deg, 1.0);
  const double cap = 4 * (G.dx + G.dy + G.rho * G.dt);
  G.clear.assign(size_t(nx) * ny * nt, 0.f);
  tbb::parallel_for(0, nt * ny, [&](int row) {
    const int it = row / ny, iy = row % ny;
    for (int ix = 0; ix < nx; ++ix)
      G.clear[G.id(ix, iy, it)] = float(clearance(cc, G.centre(ix, iy, it), cap));
  });
  G.certified.assign(G.clear.size(), 0);
  tbb::parallel_for(0, nt * ny, [&](int row) {
    const int it = row / ny, iy = row % ny;
    for (int ix = 0; ix < nx; ++ix) {
      const size_t a = G.id(ix, iy, it);
      const Pose pa = G.centre(ix, iy, it);
      const int nb[3][3] = {{ix + 1, iy, it}, {ix, iy + 1, it}, {ix, iy, (it + 1) % nt}};
      for (int k = 0; k < 3; ++k) {
        if (nb[k][0] >= nx || nb[k][1] >= ny) continue;
        const size_t b = G.id(nb[k][0], nb[k][1], nb[k][2]);
        if (certify(cc, G.rho, pa, G.cl(a), G.centre(nb[k][0], nb[k][1], nb[k][2]), G.cl(b),
                    kEdgeDepth, cap))
          G.certified[a] |= uint8_t(1 << k);
      }
    }
  });
  G.L_cert = bottleneck_levels(G, [&](size_t a, size_t b, double) {
    // An edge joins a and b; it is stored at its lower (x, y, theta) end.
    return (G.certified[a] & G.edge_bit(a, b)) || (G.certified[b] & G.edge_bit(b, a));
  });
  G.L_grid = bottleneck_levels(
      G, [&](size_t a, size_t b, double) { return G.clear[a] > 0 && G.clear[b] > 0; });
  return G;
}

struct Bound {
  double certified = kInf;  // rigorous upper bound on the true escape energy
  double grid = kInf;       // uncertified grid estimate (information only)
  bool linked = false;      // q has a certified segment to a cell with a certified escape
};

Bound upper_bound(const CollisionChecker& cc, const GridCheck& G, const Pose& q) {
  Bound b;
  const double cap = 8 * (G.dx + G.dy + G.rho * G.dt);
  const double dq = clearance(cc, q, cap);
  const double Pq = G.P(q.x, q.y);
  const int cx = int(std::floor((q.x - G.x0) / G.dx)), cy = int(std::floor((q.y - G.y0) / G.dy));
  const int ct = int(std::floor(q.theta / G.dt));
  double best_grid_dist = kInf;
  if (std::getenv("EBCS_LB_DEBUG"))
    std::printf("    q clearance %.4g, cell steps dx %.4g dy %.4g rho*dt %.4g\n", dq, G.dx, G.dy,
                G.rho * G.dt);
  // Candidate cells around q, best escape first: the first one q reaches by a proved
  // segment gives the bound.
  std::vector<std::pair<double, size_t>> cand;
  for (int ox = -3; ox <= 3; ++ox)
    for (int oy = -3; oy <= 3; ++oy)
      for (int ot = -3; ot <= 3; ++ot) {
        const int ix = cx + ox, iy = cy + oy, it = ((ct + ot) % G.nt + G.nt) % G.nt;
        if (ix < 0 || iy < 0 || ix >= G.nx || iy >= G.ny) continue;
        const size_t c = G.id(ix, iy, it);
        const Pose p = G.centre(ix, iy, it);
        if (G.L_cert[c] < kInf) cand.push_back({std::max(Pq, G.L_cert[c]) - Pq, c});
        // The grid estimate: from the nearest free centre.
        const double dist = std::hypot((p.x - q.x) / G.dx, (p.y - q.y) / G.dy) +
                            wrap_dtheta(p.theta, q.theta) / G.dt;
        if (G.clear[c] > 0 && dist < best_grid_dist) {
          best_grid_dist = dist;
          b.grid = std::max(Pq, G.L_grid[c]) - Pq;
        }
      }
  std::sort(cand.begin(), cand.end());
  for (const auto& [via, c] : cand) {
    const int ix = int(c % G.nx), iy = int(c / G.nx % G.ny), it = int(c / (size_t(G.nx) * G.ny));
    const Pose p = G.centre(ix, iy, it);
    // A certified segment from q to this cell gives an escape at max(P(q), L(c)).
    if (certify(cc, G.rho, q, dq, p, G.cl(c), kLinkDepth, cap) ||
        certify_walk(cc, G.rho, q, dq, p, G.cl(c), kLinkWalk, cap)) {
      b.linked = true;
      b.certified = via;
      break;
    }
  }
  return b;
}

// Listed cages are different ways to cage the part: no two share an escape event.
void expect_one_cage_per_escape_event(const DirectionCages& d) {
  std::set<int64_t> events;
  for (const Cage& cg : d.cages)
    EXPECT_TRUE(events.insert(cg.escape_event).second)
        << "two listed cages share the escape event " << cg.escape_event;
}

struct Case {
  std::string part, gripper;  // names in data/parts and data/grippers, or scene folders
  double angle;
  int64_t samples;
  bool scene = false;                 // part and gripper of data/scenes/<part>
  int refine = kAutoRefineRounds;  // adaptive refinement rounds (default by samples; 0: uniform)
};

int check_case(const Case& k) {
  SCOPED_TRACE(testing::Message() << k.part << " in " << k.gripper << " at " << k.angle << " deg");
  test::TempDir dir;
  SynthesizeOptions o;
  o.part_file = k.scene ? test::data_path("scenes/" + k.part + "/part.wkt")
                        : test::data_path("parts/" + k.part + ".wkt");
  o.gripper_file = k.scene ? test::data_path("scenes/" + k.part + "/gripper.wkt")
                           : test::data_path("grippers/" + k.gripper + ".wkt");
  o.out_dir = dir.path();
  o.samples = k.samples;
  o.seed = 3;
  o.direction = k.angle;
  o.min_energy = 0;  // check every cage, not only those above the paper's u_t
  o.refine = k.refine;
  const SynthesizeResult r = run_synthesis(o);
  EXPECT_EQ(r.cages.directions.size(), 1u);
  const int rounds = resolved_options(o).refine;
  if (rounds > 0) {  // the refined samples were drawn: refinement did run here
    EXPECT_EQ(r.refinement.samples_per_round.size(), size_t(rounds) + 1);
  }
  const DirectionCages& d = r.cages.directions[0];
  const ComplexFile cf = read_complex(dir.file("complex.h5"));
  const auto cc = make_checker(cf.geometry);
  expect_one_cage_per_escape_event(d);

  const GridCheck G = build_grid(*cc, k.angle, 160, 160, 64);
  // My clearance code against the exact collision test on a sample of cells: a positive
  // clearance means free.
  int checked = 0;
  for (size_t c = 0; c < G.clear.size(); c += 97)
    if (G.clear[c] > 0) {
      const int ix = int(c % G.nx), iy = int(c / G.nx % G.ny), it = int(c / (size_t(G.nx) * G.ny));
      EXPECT_FALSE(cc->in_collision(G.centre(ix, iy, it))) << "clearance code says free";
      ++checked;
    }
  EXPECT_GT(checked, 100);

  int linked = 0, finite_upper = 0, complete = 0;
  double worst_ratio = 0;
  // The 40 best-ranked cages (the highest energies: where an overestimate matters most).
  const size_t checked_cages = std::min<size_t>(d.cages.size(), 40);
  for (size_t ci = 0; ci < checked_cages; ++ci) {
    const Cage& cg = d.cages[ci];
    EXPECT_FALSE(cc->in_collision(cg.pose)) << "a reported cage pose is in collision";
    EXPECT_LE(cg.paper_energy, cg.escape_energy);
    const Bound b = upper_bound(*cc, G, cg.pose);
    linked += b.linked;
    finite_upper += b.certified < kInf;
    complete += std::isinf(cg.escape_energy);
    const double tol = 1e-9 * (1 + std::abs(cg.potential));
    if (&cg - d.cages.data() < 4 || std::getenv("EBCS_LB_DEBUG"))
      std::printf(
          "  %s/%s %5.1f deg: cage (%8.4f, %8.4f, %7.2f deg) reported %10.5g (paper %10.5g)"
          "  certified upper %10.5g  grid %10.5g%s\n",
          k.part.c_str(), k.gripper.c_str(), k.angle, cg.pose.x, cg.pose.y,
          cg.pose.theta * 180 / M_PI, cg.escape_energy, cg.paper_energy, b.certified, b.grid,
          b.linked ? "" : "  (q not linked)");
    EXPECT_LE(cg.escape_energy, b.certified + tol)
        << "REPORTED ESCAPE ENERGY ABOVE A PROVEN UPPER BOUND OF THE TRUTH at pose (" << cg.pose.x
        << ", " << cg.pose.y << ", " << cg.pose.theta << ")";
    EXPECT_LE(cg.paper_energy, b.certified + tol);
    if (b.certified < kInf && cg.escape_energy < kInf && b.certified > 0)
      worst_ratio = std::max(worst_ratio, cg.escape_energy / b.certified);
  }
  std::printf(
      "  %s/%s: %zu cages, %zu checked (%d complete), %d linked to the grid, %d with a finite "
      "certified "
      "bound; largest reported/upper ratio %.3f\n",
      k.part.c_str(), k.gripper.c_str(), d.cages.size(), checked_cages, complete, linked,
      finite_upper, worst_ratio);
  // The check must have bitten: some cages with a finite, certified escape bound, or
  // complete cages (checked against every certified escape the grid has).
  EXPECT_GT(finite_upper + complete, 0)
      << "no cage could be checked: grid too coarse for this scene";
  return complete;
}

// Every case runs with the default adaptive refinement (the samples it adds near passages and
// void bottoms must keep every energy under the certified upper bound); these two also cover
// uniform sampling and more rounds.
TEST(LowerBound, Obj1ParallelJaw) { check_case({"obj1", "parallel_jaw_fig5", 90, 20000}); }
TEST(LowerBound, Obj1ParallelJawUniform) {
  check_case({"obj1", "parallel_jaw_fig5", 90, 20000, false, 0});
}
TEST(LowerBound, Obj7ZymarkThreeRounds) {
  check_case({"obj7", "zymark_fig5", 90, 20000, false, 3});
}
TEST(LowerBound, Obj3Barrett) { check_case({"obj3", "barrett_fig5", 90, 20000}); }
TEST(LowerBound, Obj5Zymark) { check_case({"obj5", "zymark_fig5", 90, 20000}); }
TEST(LowerBound, Obj1ParallelJawAt60) { check_case({"obj1", "parallel_jaw_fig5", 60, 20000}); }
// The cup scene: the true escape energy is known (3.5 from the lowest pose), so here the
// certified bound should be close to the truth and the check tight.
TEST(LowerBound, CupScene) { check_case({"cup", "", 90, 20000, true}); }
// A complete cage: the grid must find no certified escape from it.
TEST(LowerBound, Obj1FourFingerCompleteCage) {
  EXPECT_GT(check_case({"obj1", "four_finger_disc_fig5_row2", 90, 30000}), 0)
      << "expected a complete cage at 30k samples";
}
TEST(LowerBound, Obj5BarrettAt120) { check_case({"obj5", "barrett_fig5", 120, 20000}); }

// The cage grouping on a real part: the escape events in cages.h5 are those of a fresh
// union-find sweep over the run's complex and filtration, no two listed cages share one, and
// the compact diagram counts every pair.
TEST(LowerBound, Obj3ParallelJawOneCagePerEscapeEvent) {
  test::TempDir dir;
  SynthesizeOptions o;
  o.part_file = test::data_path("parts/obj3.wkt");
  o.gripper_file = test::data_path("grippers/parallel_jaw_fig5.wkt");
  o.out_dir = dir.path();
  o.samples = 10000;
  o.seed = 3;
  const SynthesizeResult r = run_synthesis(o);
  ASSERT_EQ(r.cages.directions.size(), 1u);
  const DirectionCages d = read_cages(dir.file("cages-0.h5")).directions.at(0);
  ASSERT_EQ(d.cages.size(), r.cages.directions[0].cages.size());
  EXPECT_GT(d.cages.size(), 0u);
  expect_one_cage_per_escape_event(d);
  const ComplexFile cf = read_complex(dir.file("complex.h5"));
  const FiltrationFile ff = read_filtration(dir.file("filtration-0.h5"));
  const PersistenceResult pr =
      union_find_persistence(cf.complex, ff.directions.at(0));
  EXPECT_EQ(int64_t(d.pairs.size()) + d.zero_persistence_pairs, int64_t(pr.pairs.size()));
  EXPECT_GT(d.zero_persistence_pairs, int64_t(d.pairs.size()));
  size_t grouped = 0;
  for (const PairStatus s : d.status) grouped += s == PairStatus::kSameEscape;
  for (const Cage& cg : d.cages) {
    const size_t t = size_t(cg.tetrahedron);
    const int64_t event = pr.voids.escape_triangle[t] >= 0
                              ? int64_t(pr.voids.escape_triangle[t])
                              : -1 - int64_t(pr.voids.caged_component[t]);
    EXPECT_EQ(cg.escape_event, event);
    EXPECT_EQ(cg.escape_level, pr.voids.escape_level[t]);
  }
  std::printf(
      "  obj3/parallel_jaw_fig5 at 10k: %zu cages listed, %zu pairs same-escape, %zu pairs with "
      "persistence, %lld zero-persistence pairs\n",
      d.cages.size(), grouped, d.pairs.size(), (long long)d.zero_persistence_pairs);
}

}  // namespace
}  // namespace ebcs
