#include "common/geometry/gripper_generator.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace ebcs {
namespace {

void require_positive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0))
    throw std::invalid_argument(std::string(name) + " must be a positive finite number (got " +
                                std::to_string(v) + ")");
}

Ring rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

}  // namespace

Shape parallel_jaw(double jaw_width, double jaw_height, double opening) {
  require_positive(jaw_width, "jaw width");
  require_positive(jaw_height, "jaw height");
  require_positive(opening, "opening");
  const double h = jaw_height / 2, o = opening / 2;
  Shape s;
  s.polygons.push_back({rectangle(-o - jaw_width, -h, -o, h), {}});
  s.polygons.push_back({rectangle(o, -h, o + jaw_width, h), {}});
  return s;
}

Shape disc_fingers(double radius, const std::vector<Vec2>& centres, int segments) {
  require_positive(radius, "disc radius");
  if (segments < 8)
    throw std::invalid_argument("segments must be at least 8 (got " + std::to_string(segments) +
                                ")");
  if (centres.empty()) throw std::invalid_argument("at least one disc centre is needed");
  const double pi = std::acos(-1.0);
  Shape s;
  for (const Vec2& c : centres) {
    if (!std::isfinite(c.x) || !std::isfinite(c.y))
      throw std::invalid_argument("disc centres must be finite");
    Ring r;
    r.reserve(size_t(segments));
    for (int k = 0; k < segments; ++k) {
      const double a = 2 * pi * k / segments;
      r.push_back({c.x + radius * std::cos(a), c.y + radius * std::sin(a)});
    }
    s.polygons.push_back({std::move(r), {}});
  }
  return s;
}

std::vector<Vec2> ring_centres(int n, double ring_radius, double phase_deg) {
  if (n < 1)
    throw std::invalid_argument("ring needs at least 1 finger (got " + std::to_string(n) + ")");
  if (!std::isfinite(ring_radius) || ring_radius < 0)
    throw std::invalid_argument("ring radius must be finite and non-negative");
  if (!std::isfinite(phase_deg)) throw std::invalid_argument("phase must be finite");
  const double pi = std::acos(-1.0);
  std::vector<Vec2> c;
  for (int k = 0; k < n; ++k) {
    const double a = (phase_deg + 360.0 * k / n) * pi / 180.0;
    c.push_back({ring_radius * std::cos(a), ring_radius * std::sin(a)});
  }
  return c;
}

std::vector<Vec2> parse_centres(const std::string& text) {
  std::vector<Vec2> out;
  size_t pos = 0;
  auto bad = [&](const std::string& why) {
    return std::invalid_argument("bad centre list '" + text + "': " + why +
                                 " (expected \"x1,y1;x2,y2;...\")");
  };
  auto number = [&](size_t& p) {
    while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    const char* b = text.c_str() + p;
    char* e = nullptr;
    double v = std::strtod(b, &e);
    if (e == b) throw bad("expected a number at position " + std::to_string(p + 1));
    if (!std::isfinite(v)) throw bad("non-finite number");
    p += size_t(e - b);
    while (p < text.size() && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
    return v;
  };
  while (true) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    if (pos >= text.size()) break;
    Vec2 c;
    c.x = number(pos);
    if (pos >= text.size() || text[pos] != ',') throw bad("expected ',' between x and y");
    ++pos;
    c.y = number(pos);
    out.push_back(c);
    if (pos >= text.size()) break;
    if (text[pos] != ';') throw bad("expected ';' between centres");
    ++pos;
  }
  if (out.empty()) throw bad("no centres");
  return out;
}

}  // namespace ebcs
