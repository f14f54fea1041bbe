#pragma once
// The filtration of one direction: every simplex's value and the simplexwise order.
//
// Simplices enter in *decreasing* value, faces before cofaces on ties (lower dimension
// first), then by their canonical index within the dimension: a total order that depends on
// nothing but the complex and the direction. Three value rules (FiltrationValues):
//
// kMinVertex (the paper's rule): f(sigma) = +inf for sigma in A, else min over its vertices
//   of P, P(x, y) = F d.(x, y).
//
// kBallAware: vertices as above; a simplex sigma not in A gets
//   f(sigma) = min( b(sigma), min over the faces tau of sigma of f(tau) ),
//   b(sigma) = max( P(v0), min( min_{k != 0} P(v_k), P(v0) + r0 * m - margin ) ),
//   computed bottom-up (edges, triangles, tetrahedra); v0 is the lowest vertex of sigma (first
//   in the simplex's vertex order on ties), r0 its ball radius (0 for frame vertices), and
//   m = min_k g3.(v_k - v0) / |v_k - v0|, g3 = (g[0], g[1], 0) the lifted gradient, vertex
//   positions lifted with the simplex's period shifts.
//   Why it is sound (every escape level stays a lower bound): what the filtration needs is
//   that every collision-free pose q with P(q) <= c lies in the relative interior of some
//   simplex sigma not in A with f(sigma) <= c. The open ball of radius r0 around v0 lies in
//   the collision space, so a free q in sigma is p = v0 + t u with t >= r0 and u a unit vector
//   of the cone spanned by the edge vectors e_k = v_k - v0. If g3.u >= 0,
//   P(p) >= P(v0) + r0 g3.u; if g3.u < 0, P decreases along the ray until it leaves sigma
//   through the face opposite v0, where P >= min_{k != 0} P(v_k). The minimum of g3.u over the
//   cone is m: u = sum l_k e_k / |sum l_k e_k| (l_k >= 0) gives
//   g3.u = sum l_k g3.e_k / |sum l_k e_k| >= m sum l_k |e_k| / |sum l_k e_k| >= m when m >= 0,
//   and m >= 0 because v0 is the lowest vertex (g3.e_k = P(v_k) - P(v0)); so the planar-face
//   and interior candidates of a general cone never occur. Hence b(sigma) <= min P over the
//   free part of sigma (the clamp to P(v0) is harmless: P >= P(v0) on all of sigma). Taking
//   the min with the faces' values only lowers values, so the property survives, and it makes
//   f monotone: f(face) >= f(coface). `margin` covers rounding: a bound on the error of the
//   computed edge directions (from the coordinates' magnitude over the edge length) times
//   |g|, plus 1e-12 relative; a simplex whose lower bound of m is not positive, or whose
//   edges are too short for their coordinates (direction error above 1e-6), keeps P(v0).
//   With every radius 0, kBallAware equals kMinVertex exactly.
//
// kCovered (the default): kBallAware, except that edges and triangles get a certified lower
//   bound of P over the simplex minus nearby balls (common/persistence/cover_bounds.h), where
//   it can change the result (b(sigma) below its faces' values; a simplex the balls cover
//   whole gets +inf, like a simplex of A, before the lowering): an edge is
//     max(b(sigma), covered_edge_bound(sigma, balls of its vertices and of every vertex of a
//     triangle on it)),
//   then lowered to its vertices; a triangle is
//     max(b(sigma), covered_triangle_bound(sigma, balls of its vertices and of the fourth
//     vertices of the tetrahedra on either side)),
//   then lowered to its edges. Sound for the same reason: every ball used lies in the
//   collision space, so each is a lower bound of P over sigma's free part, and so is the max
//   of two. This is what makes a narrow passage count: there the free part of a triangle is
//   the gap that its balls leave in its middle, and the stretch of an edge between its two
//   balls is often covered by the balls around it. Tetrahedra keep b(sigma): a tetrahedron is
//   never above its faces, so an escape level is always a triangle's or an edge's value.
//   With every radius 0 it equals kMinVertex exactly too.
#include <array>
#include <cmath>
#include <cstddef>  // complex.h uses size_t without including it
#include <cstdint>
#include <vector>

#include "common/complex/complex.h"
#include "common/persistence/cover_bounds.h"

namespace ebcs {

// A simplex of any dimension as one integer: dim in the top bits, index below.
struct SimplexId {
  static constexpr int kShift = 40;
  static int64_t make(int dim, int64_t index) { return (int64_t(dim) << kShift) | index; }
  static int dim(int64_t id) { return int(id >> kShift); }
  static int64_t index(int64_t id) { return id & ((int64_t(1) << kShift) - 1); }
};

// The default direction (gravity: 90 degrees, d points up, so P grows upward) and force bound
// F; every options struct and record with a direction starts from these.
constexpr double kDefaultDirectionDeg = 90;
constexpr double kDefaultForceBound = 1;

struct Filtration {
  double angle_deg = kDefaultDirectionDeg;  // direction d at angle alpha from +x, counter-clockwise
  double force = kDefaultForceBound;        // F
  // value[dim][index]
  std::vector<double> value[4];
  // All simplices of all dimensions in filtration order (decreasing value), as SimplexId.
  std::vector<int64_t> order;
};

// The gradient (F cos a, F sin a) of P, a = angle_deg in radians: P(x, y) = g[0] x + g[1] y.
// Exact multiples of 90 degrees give exact components (cos 90 = 0, not 6e-17), so gravity
// along an axis ties every vertex of a grid row exactly.
std::array<double, 2> potential_gradient(double angle_deg, double force);

enum class FiltrationValues { kMinVertex, kBallAware, kCovered };

// Edges, triangles and tetrahedra (pockets) known to lie wholly in the collision space beyond
// what the balls show (common/cages/certified_walls.h): with kCovered, make_filtration gives
// them +inf, the exact minimum of P over their empty free part, as it gives those their balls
// cover whole; empty vectors: none. Counts and the vertices evaluated, for the record.
struct WholeInCollision {
  std::vector<uint8_t> edge, triangle, tetrahedron;
  int64_t edges = 0, triangles = 0, tetrahedra = 0, evaluations = 0;
};

// The edges, triangles and tetrahedra whose value can be finite in some direction: all but
// those in A and those the walls certify whole with every face so (recursively), which are
// +inf in every direction (and so are their faces, so lowering leaves them +inf). About one in
// nine at 200,000 samples (obj1 in the jaw: 76,000 of 951,000 edges, 178,000 of 1,645,000
// triangles, 106,000 of 822,000 tetrahedra). They depend on the complex and the walls alone:
// made once (finite_candidates, which also checks the complex's alpha flags, the walls' sizes
// and every vertex and face index), then each direction's make_filtration computes, lowers and
// sorts these alone, and gives the others +inf. Made with `walls` (null: none); made again
// after the walls change.
struct FiniteCandidates {
  std::vector<int32_t> open[4];  // ascending indices by dimension ([0] unused: every vertex)
  const WholeInCollision* walls = nullptr;
  std::array<size_t, 4> counts{};  // the complex's simplices by dimension
};
FiniteCandidates finite_candidates(const Complex& complex, const WholeInCollision* walls);

// The filtration of `complex` for direction angle_deg and force F: value[dim] for dims 0..3
// and `order` (decreasing value; ties: lower dim first, then lower index), sorted with
// tbb::parallel_sort on a strict total order (order-preserving 64-bit key of the value, then
// SimplexId), so the result does not depend on the number of threads. Throws
// std::invalid_argument on a non-finite angle or force, a non-finite vertex potential, alpha
// flags whose sizes do not match the simplex counts, a vertex index out of range, and for
// kBallAware also on radii, samples, shifts or boundary relations of the wrong size or range,
// a negative or non-finite radius, or a non-finite period.
//
// `candidates`: finite_candidates(complex, walls) made once for the complex's directions
// (null: made here), with the walls that kCovered takes (null for the other rules); throws
// std::invalid_argument if they were made with other walls or for a complex of other sizes.
Filtration make_filtration(const Complex& complex, double angle_deg, double force,
                           FiltrationValues values = FiltrationValues::kCovered,
                           const WholeInCollision* walls = nullptr,
                           const FiniteCandidates* candidates = nullptr);

// b(sigma) of kBallAware for one simplex of 1 to 4 vertices (before the min with its faces):
// lifted[k] the lifted position of vertex k (shift applied), potential[k] = P(vertex k),
// radius[k] its ball radius (0 if free), g the gradient of P. Exposed for tests.
double ball_aware_simplex_bound(const std::array<double, 3>* lifted, const double* potential,
                                const double* radius, int num_vertices,
                                const std::array<double, 2>& g);

// Sets `order` from `value` (the order make_filtration gives): after a caller raised values
// (escape carving, common/cages/escape_carving.h).
void sort_filtration(Filtration& filtration);
// A simplex (SimplexId) whose value changed since `order` was made, and its value then.
struct ChangedValue {
  int64_t id;
  double was;
};
// The same as sort_filtration when only the simplices in `changed` changed value since
// `order` was made: they are moved to their places, the rest keep theirs (found by bisection,
// then moved in blocks: no sort of the whole, no pass over it before the first place that
// changes). Throws if a changed simplex is not where its earlier value puts it (for many
// changes the whole is sorted, and the earlier values are not read).
void reorder_changed(Filtration& filtration, std::vector<ChangedValue> changed);

// Values of `filtration` closer than this are equal up to rounding: 1e-9 of the largest vertex
// value (a potential, so it scales with the scene). Escape carving and refinement targets
// break such near-ties by index, so that their discrete choices do not flip with the scene's
// scale (tests/integration/test_scale_invariance.cpp); 0 if no vertex value is finite.
double rounding_tolerance(const Filtration& filtration);
// The key that orders values with near-ties merged: v quantized to `tolerance` (v itself when
// the tolerance is 0 or v is not finite). Sorting by (key, index) orders values that differ
// by rounding only by index.
inline double near_tie_key(double v, double tolerance) {
  return tolerance > 0 && std::isfinite(v) ? std::floor(v / tolerance) : v;
}

// ---- kCovered's parts, shared with escape carving -------------------------------------------
// Vertex v's lifted position moved by `shift` periods along theta (a simplex's representative).
// Inline: the bounds, the walls and carving call it for every corner they read.
inline std::array<double, 3> shifted_vertex_position(const Complex& complex, int32_t v, int shift) {
  std::array<double, 3> p = complex.vertex_position[size_t(v)];
  p[2] += double(shift) * complex.period;
  return p;
}
// P at every vertex, P(x, y) = g[0] x + g[1] y (g from potential_gradient): the potentials
// every value rule and escape carving interpolate.
std::vector<double> vertex_potentials(const Complex& complex, const std::array<double, 2>& g);
// The ball radius of every vertex as the value rules use it: 0 for frame vertices (free).
// Throws std::invalid_argument on a negative or non-finite radius or wrong sizes.
std::vector<double> cover_radii(const Complex& complex);
// The triangles on each edge (CSR: edge e's are triangle[start[e] .. start[e + 1])).
struct EdgeTriangles {
  std::vector<int64_t> start;
  std::vector<int32_t> triangle;
};
EdgeTriangles edge_triangles(const Complex& complex);
// The same for the given edges only (distinct; row k is edges[k]'s triangles, ascending): one
// pass over the triangles, for a few of the edges (kCovered's, those whose bound can matter).
// `among`: the triangles to pass over (ascending, holding every triangle on those edges: the
// finite candidates' triangles for candidate edges, since a triangle on an open edge is open);
// null: all. Throws std::invalid_argument on an index out of range.
EdgeTriangles edge_triangles(const Complex& complex, const std::vector<int32_t>& edges,
                             const std::vector<int32_t>* among = nullptr);
// The triangles on edge e, ascending (as edge_triangles lists them), found by walking around
// the edge from triangle t0 (one of them) through the tetrahedra: for the few edges escape
// carving works on, without the whole table (12 bytes a triangle). The triangles on an edge
// form a cycle through their cofaces, or a path whose two ends reach the outside cell; both
// are walked. Throws std::invalid_argument if t0 is not on e or an index is out of range.
std::vector<int32_t> triangles_around_edge(const Complex& complex, int32_t e, int32_t t0);
// The balls kCovered subtracts from edge e (its vertices' and those of every vertex of a
// triangle on it, `triangles`: a row of edge_triangles, or triangles_around_edge) and from
// triangle t (its vertices' and the fourth vertices of the tetrahedra on either side), placed
// in the simplex's frame, appended to `balls`. The triangle's returns false on a coface index
// out of range.
void edge_cover_balls(const Complex& complex, const std::vector<double>& radius,
                      const int32_t* triangles, size_t count, size_t e, CoverBalls& balls);
bool triangle_cover_balls(const Complex& complex, const std::vector<double>& radius, size_t t,
                          CoverBalls& balls);

// position[dim][index]: where simplex (dim, index) stands in filtration.order.
using FiltrationPositions = std::array<std::vector<int64_t>, 4>;
FiltrationPositions filtration_positions(const Filtration& filtration);

}  // namespace ebcs
