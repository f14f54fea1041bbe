#pragma once
// A closed ring without its straight vertices, for any CGAL kernel's points. Included only by
// *_cgal.cpp files (like cgal_kernel.h): the mesh reader's silhouettes (exact points) and the
// convex decomposition's outlines (double points, exact predicates).
#include <CGAL/enum.h>

#include <vector>

namespace ebcs::cgal {

// b can go: it repeats a or c, or lies exactly on the segment from a to c.
template <class Point>
bool straight_vertex(const Point& a, const Point& b, const Point& c) {
  return a == b || b == c ||
         (CGAL::orientation(a, b, c) == CGAL::COLLINEAR &&
          CGAL::collinear_are_ordered_along_line(a, b, c));
}

// The ring's vertices without repeats and without vertices exactly on the segment between
// their neighbours (the same point set), in linear time.
template <class Point>
std::vector<Point> without_straight_vertices(const std::vector<Point>& r) {
  std::vector<Point> out;
  out.reserve(r.size());
  for (const Point& p : r) {
    if (!out.empty() && out.back() == p) continue;
    while (out.size() >= 2 && straight_vertex(out[out.size() - 2], out.back(), p)) out.pop_back();
    out.push_back(p);
  }
  bool changed = true;
  while (changed && out.size() >= 3) {
    changed = false;
    const size_t n = out.size();
    if (straight_vertex(out[n - 2], out[n - 1], out[0])) {
      out.pop_back();
      changed = true;
    } else if (straight_vertex(out[n - 1], out[0], out[1])) {
      out.erase(out.begin());
      changed = true;
    }
  }
  return out;
}

}  // namespace ebcs::cgal
