// The fast H2 engine: union-find over the complement, swept in increasing filtration order.
//
// By duality (de Silva, Morozov, Vejdemo-Johansson: a boundary matrix and its anti-transpose
// have the same pivot pairs), the (triangle, tetrahedron) pairs of the decreasing filtration
// are the 0-dimensional pairs of the dual graph swept backwards: 3-cells are nodes (the outside
// cell first, at -inf), triangles are edges joining their two cofaces, and a triangle that
// merges two components kills the younger one (the one whose oldest 3-cell entered later).
//
// Every component's tetrahedra are kept as a linked list, spliced on union. The members of any
// component that ever existed then form one contiguous run of the final lists, so a void (the
// dying component) and an escape event (a component joining the outside) are each recorded as
// (head, count) and read off the flattened lists afterwards: linear in the complex plus the
// output.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/persistence/persistence.h"

namespace ebcs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A component's list of tetrahedra as recorded at a union: during the sweep `head` is its
// first tetrahedron (-1: empty); once the lists are flattened it becomes the run's start in
// the flat list. 8 bytes, so a Death is 16 and an Escape 12 (there is one of each per union,
// about one per tetrahedron: they were the persistence stage's largest arrays).
struct Run {
  int32_t head;   // first tetrahedron, then the run's start in `flat`
  int32_t count;  // < 2^31: the tetrahedra are (checked below)
};

struct Death {
  int32_t triangle;
  int32_t tetrahedron;  // the dying component's oldest tetrahedron
  Run run;
};

// A component joining the outside's; its level is the triangle's value (+inf: never joined
// at a finite level).
struct Escape {
  Run run;
  int32_t triangle;
};

// One node per 3-cell, in two arrays: its parent (-1: not entered yet), all that find_root
// reads, and what describes the component while the node is a root (20 bytes). Apart, the
// parents of the whole complex (4 bytes a cell) stay in cache far better than within
// 24-byte nodes: the sweep's root searches were most of its time, all over memory. The
// oldest 3-cell is `oldest` (its index: reading it off the order at oldest_position was a
// miss in memory at every union), entered at oldest_position (the outside node's is
// order.size()), and the number of tetrahedra in the list is size less one if the component
// holds the outside node.
struct Root {
  int32_t size;  // 3-cells in the component (union by size)
  int32_t head;  // list of the component's tetrahedra (-1: empty)
  int32_t tail;
  int32_t oldest_position;  // filtration position of the oldest 3-cell: larger = older
  int32_t oldest;           // the oldest 3-cell (the outside node's own index)
};

int32_t find_root(std::vector<int32_t>& parent, int32_t x) {
  while (parent[size_t(x)] != x) {
    const int32_t up = parent[size_t(parent[size_t(x)])];
    parent[size_t(x)] = up;  // path halving
    x = up;
  }
  return x;
}

template <class T>
void release(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

}  // namespace

PersistenceResult union_find_persistence(const Complex& complex, const Filtration& filtration,
                                         PersistencePairs keep) {
  const size_t nt = complex.num_tetrahedra();
  const size_t nf = complex.num_triangles();
  if (filtration.value[2].size() != nf || filtration.value[3].size() != nt)
    throw std::invalid_argument("union-find engine: filtration does not match the complex");
  if (complex.triangle_cofaces.size() != nf)
    throw std::invalid_argument("union-find engine: triangle_cofaces has the wrong size");
  if (nt >= size_t(std::numeric_limits<int32_t>::max()))
    throw std::invalid_argument("union-find engine: too many tetrahedra");
  if (filtration.order.size() >= size_t(std::numeric_limits<int32_t>::max()))
    throw std::invalid_argument("union-find engine: too many simplices");
  const int32_t outside = int32_t(nt);  // node of the outside 3-cell
  const size_t num_nodes = nt + 1;
  const std::vector<int64_t>& order = filtration.order;
  const int32_t outside_position = int32_t(order.size());  // enters first, at -inf
  // The tetrahedra in a component's list.
  auto count = [&](const Root& n) {
    return n.size - (n.oldest_position == outside_position ? 1 : 0);
  };

  std::vector<int32_t> parent(num_nodes, -1);
  // Written when a node enters (a root's fields are read only once it has).
  std::vector<Root> roots(num_nodes);
  std::vector<int32_t> next(nt, -1);
  parent[size_t(outside)] = outside;
  roots[size_t(outside)] = {1, -1, -1, outside_position, outside};

  // Every union is a death (the younger component dies), and at most one escape: at most nt
  // of each, reserved at once (a reservation costs no memory until it is written; grown by
  // doubling, the escapes held up to three times their size as they moved).
  std::vector<Death> deaths;
  deaths.reserve(nt);
  int64_t zero_pairs = 0;  // left out (PersistencePairs::kPositive)
  std::vector<Escape> escapes;
  escapes.reserve(nt);
  // The components of the free complement (finite values), taken once, when the sweep
  // reaches the +inf simplices (those in A) or ends: which never-escaping component each
  // cell is in.
  std::vector<int32_t> caged_component(nt, -1);
  bool caged_taken = false;
  auto take_caged_components = [&] {
    caged_taken = true;
    for (size_t t = 0; t < nt; ++t) {
      if (parent[t] < 0) {
        caged_component[t] = int32_t(t);  // not entered yet: a cell of A
        continue;
      }
      const int32_t r = find_root(parent, int32_t(t));
      if (roots[size_t(r)].oldest_position != outside_position)
        caged_component[t] = roots[size_t(r)].oldest;
    }
  };
  // The sweep reads the triangles' cofaces, the cells' nodes and the values in filtration
  // order, all over memory: they are prefetched a few steps ahead (the cofaces further, so
  // that their nodes can be fetched from them).
  constexpr size_t kAhead = 32;
  auto prefetch_far = [&](size_t q) {
    const int d = SimplexId::dim(order[q]);
    const size_t i = size_t(SimplexId::index(order[q]));
    if (d == 2 && i < nf) {
      __builtin_prefetch(&complex.triangle_cofaces[i]);
      __builtin_prefetch(&filtration.value[2][i]);  // read if the triangle kills
    }
  };
  auto prefetch_near = [&](size_t q) {
    const int d = SimplexId::dim(order[q]);
    const size_t i = size_t(SimplexId::index(order[q]));
    if (d == 3 && i < nt) __builtin_prefetch(&parent[i], 1), __builtin_prefetch(&roots[i], 1);
    if (d != 2 || i >= nf) return;
    for (const int32_t cell : complex.triangle_cofaces[i])
      if (cell >= 0 && size_t(cell) < nt) __builtin_prefetch(&parent[size_t(cell)], 1);
  };
  // The +inf simplices come first in the order (decreasing values): they hold positions
  // [0, finite_from), found by bisection, so the sweep need not read each simplex's value
  // (all over memory) to see where they start. The components are taken when the sweep
  // reaches the first triangle or tetrahedron among them, as before.
  auto value_at = [&](size_t q) {
    const int d = SimplexId::dim(order[q]);
    const int64_t i = SimplexId::index(order[q]);
    if (d < 0 || d > 3 || i < 0 || size_t(i) >= filtration.value[size_t(d)].size())
      throw std::invalid_argument("union-find engine: simplex out of range in the order");
    return filtration.value[size_t(d)][size_t(i)];
  };
  size_t finite_from = 0;
  for (size_t hi = order.size(); finite_from < hi;) {
    const size_t mid = finite_from + (hi - finite_from) / 2;
    if (value_at(mid) == kInf)
      finite_from = mid + 1;
    else
      hi = mid;
  }
  // kPositive: the deaths of zero persistence (as extract_cages tells a void: not
  // birth > death) are left out in batches. Each reads two values all over memory; told at
  // each union, the sweep waited for them one by one, and in a batch they are fetched side by
  // side (the batch keeps the memory of the deaths to those kept).
  constexpr size_t kPending = 4096;
  std::vector<Death> pending;
  if (keep != PersistencePairs::kAll) pending.reserve(kPending);
  auto keep_positive = [&] {
    for (const Death& d : pending) {
      __builtin_prefetch(&filtration.value[2][size_t(d.triangle)]);
      __builtin_prefetch(&filtration.value[3][size_t(d.tetrahedron)]);
    }
    for (const Death& d : pending) {
      if (filtration.value[2][size_t(d.triangle)] > filtration.value[3][size_t(d.tetrahedron)])
        deaths.push_back(d);
      else
        ++zero_pairs;
    }
    pending.clear();
  };
  for (size_t p = order.size(); p-- > 0;) {
    if (p >= kAhead) prefetch_far(p - kAhead);
    if (p >= kAhead / 2) prefetch_near(p - kAhead / 2);
    const int dim = SimplexId::dim(order[p]);
    const int64_t index = SimplexId::index(order[p]);
    if (!caged_taken && dim >= 2 && p < finite_from) {
      take_caged_components();
      if (keep == PersistencePairs::kFiniteBirth) break;
    }
    if (dim == 3) {
      if (index < 0 || size_t(index) >= nt || parent[size_t(index)] >= 0)
        throw std::invalid_argument("union-find engine: bad or repeated tetrahedron in the order");
      parent[size_t(index)] = int32_t(index);
      roots[size_t(index)] = {1, int32_t(index), int32_t(index), int32_t(p), int32_t(index)};
    } else if (dim == 2) {
      if (index < 0 || size_t(index) >= nf)
        throw std::invalid_argument("union-find engine: triangle out of range in the order");
      int32_t c[2];
      for (int k = 0; k < 2; ++k) {
        const int32_t cell = complex.triangle_cofaces[size_t(index)][size_t(k)];
        if (cell != kOutside && (cell < 0 || size_t(cell) >= nt))
          throw std::invalid_argument("union-find engine: triangle coface out of range");
        c[k] = cell == kOutside ? outside : cell;
        if (parent[size_t(c[k])] < 0)
          throw std::invalid_argument(
              "union-find engine: a triangle precedes its coface in the reversed order "
              "(faces must enter before cofaces)");
      }
      int32_t ra = find_root(parent, c[0]), rb = find_root(parent, c[1]);
      if (ra == rb) continue;
      // rb: the younger component, which dies.
      if (roots[size_t(ra)].oldest_position < roots[size_t(rb)].oldest_position) std::swap(ra, rb);
      Root& a = roots[size_t(ra)];
      Root& b = roots[size_t(rb)];
      const Run run{b.head, count(b)};
      if (keep == PersistencePairs::kAll) {
        deaths.push_back({int32_t(index), b.oldest, run});
      } else if (caged_taken) {
        // Past the finite levels the triangle is +inf, so the pair is of positive persistence
        // exactly when the dying component's oldest cell is finite, i.e. entered at a finite
        // position (no value need be read).
        if (b.oldest_position >= int32_t(finite_from))
          deaths.push_back({int32_t(index), b.oldest, run});
        else
          ++zero_pairs;
      } else {
        pending.push_back({int32_t(index), b.oldest, run});
        if (pending.size() == kPending) keep_positive();
      }
      // An escape past the finite levels is at +inf: escape_level's default, not recorded.
      if (a.oldest_position == outside_position && !caged_taken)
        escapes.push_back({run, int32_t(index)});
      // The union: b's list spliced after a's, a's age.
      Root u = a;
      if (u.head < 0) {
        u.head = b.head;
        u.tail = b.tail;
      } else if (b.head >= 0) {
        next[size_t(u.tail)] = b.head;
        u.tail = b.tail;
      }
      u.size += b.size;
      if (a.size >= b.size) {
        parent[size_t(rb)] = ra;
        a = u;
      } else {
        parent[size_t(ra)] = rb;
        b = u;
      }
    }
  }
  // (kFiniteBirth: the +inf tetrahedra were never reached.)
  size_t entered = 0;
  for (size_t t = 0; t < nt; ++t) {
    if (parent[t] >= 0)
      ++entered;
    else if (keep != PersistencePairs::kFiniteBirth || filtration.value[3][t] != kInf)
      throw std::invalid_argument("union-find engine: the order misses a tetrahedron");
  }
  if (!caged_taken) take_caged_components();
  keep_positive();

  // Flatten the final lists: every recorded run is contiguous in `flat`. Each run's head
  // becomes its start there, and the lists are let go before the result is made (the result's
  // arrays and the sweep's were, together, the stage's peak).
  std::vector<int32_t> flat;
  flat.reserve(nt);
  {
    std::vector<int32_t> where(nt, -1);
    for (size_t r = 0; r < num_nodes; ++r) {
      if (parent[r] != int32_t(r)) continue;
      for (int32_t t = roots[r].head; t >= 0; t = next[size_t(t)]) {
        where[size_t(t)] = int32_t(flat.size());
        flat.push_back(t);
      }
    }
    if (flat.size() != entered)
      throw std::logic_error("union-find engine: lost tetrahedra in the lists");
    release(parent);
    release(roots);
    release(next);
    auto to_start = [&](Run& run) { run.head = run.head < 0 ? 0 : where[size_t(run.head)]; };
    for (Death& d : deaths) to_start(d.run);
    for (Escape& e : escapes) to_start(e.run);
  }

  PersistenceResult result;
  result.zero_persistence_pairs = zero_pairs;
  VoidStructure& voids = result.voids;
  voids.escape_level.assign(nt, kInf);
  voids.escape_triangle.assign(nt, -1);
  for (const Escape& e : escapes) {
    const double level = filtration.value[2][size_t(e.triangle)];
    const int32_t tri = level == kInf ? -1 : e.triangle;
    for (int64_t k = 0; k < e.run.count; ++k) {
      const size_t t = size_t(flat[size_t(e.run.head + k)]);
      voids.escape_level[t] = level;
      voids.escape_triangle[t] = tri;
    }
  }
  release(escapes);
  voids.caged_component = std::move(caged_component);

  // Pairs sorted by birth triangle (each triangle kills at most once): by a table of the
  // triangles when most kill, by a sort of the few otherwise (the positive pairs alone).
  std::vector<int32_t> by_triangle;
  if (deaths.size() * 8 < nf) {
    by_triangle.resize(deaths.size());
    for (size_t i = 0; i < deaths.size(); ++i) by_triangle[i] = int32_t(i);
    std::sort(by_triangle.begin(), by_triangle.end(), [&](int32_t a, int32_t b) {
      return deaths[size_t(a)].triangle < deaths[size_t(b)].triangle;
    });
  } else {
    std::vector<int32_t> death_of_triangle(nf, -1);
    for (size_t i = 0; i < deaths.size(); ++i)
      death_of_triangle[size_t(deaths[i].triangle)] = int32_t(i);
    by_triangle.reserve(deaths.size());
    for (const int32_t i : death_of_triangle)
      if (i >= 0) by_triangle.push_back(i);
  }
  result.pairs.resize(deaths.size());
  voids.void_offsets.resize(deaths.size() + 1);
  voids.void_offsets[0] = 0;
  for (size_t i = 0; i < deaths.size(); ++i) {
    const Death& d = deaths[size_t(by_triangle[i])];
    PersistencePair& pair = result.pairs[i];
    pair.birth_triangle = d.triangle;
    pair.death_tetrahedron = d.tetrahedron;
    pair.birth = filtration.value[2][size_t(d.triangle)];
    pair.death = filtration.value[3][size_t(d.tetrahedron)];
    voids.void_offsets[i + 1] = voids.void_offsets[i] + d.run.count;
  }
  voids.void_tetrahedra.resize(size_t(voids.void_offsets.back()));
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, deaths.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
        for (size_t i = r.begin(); i != r.end(); ++i) {
          const Death& d = deaths[size_t(by_triangle[i])];
          std::copy(flat.begin() + d.run.head, flat.begin() + d.run.head + d.run.count,
                    voids.void_tetrahedra.begin() + voids.void_offsets[i]);
        }
      });
  return result;
}

}  // namespace ebcs
