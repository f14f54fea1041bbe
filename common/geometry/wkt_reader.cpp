// WKT POLYGON / MULTIPOLYGON reading and canonical writing.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/geometry/shape_io.h"
#include "common/util/errors.h"

namespace ebcs {
namespace {

class WktParser {
 public:
  WktParser(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  Shape parse() {
    skip_ws();
    std::string kw = upper(word());
    if (kw.empty()) fail_not_wkt("expected POLYGON or MULTIPOLYGON");
    Shape shape;
    if (kw == "POLYGON") {
      if (try_empty()) fail_empty("POLYGON EMPTY");
      shape.polygons.push_back(polygon());
    } else if (kw == "MULTIPOLYGON") {
      if (try_empty()) fail_empty("MULTIPOLYGON EMPTY");
      expect('(');
      do {
        shape.polygons.push_back(polygon());
      } while (accept(','));
      expect(')');
    } else {
      fail_not_wkt("unknown geometry keyword '" + kw + "' (expected POLYGON or MULTIPOLYGON)",
                   pos_ - kw.size());
    }
    skip_ws();
    if (pos_ < s_.size()) fail_not_wkt("unexpected text after the geometry");
    if (shape.polygons.empty()) fail_empty("no polygons");
    return shape;
  }

 private:
  const std::string& s_;
  const std::string& source_;
  size_t pos_ = 0;

  static std::string upper(std::string w) {
    for (char& c : w) c = char(std::toupper(static_cast<unsigned char>(c)));
    return w;
  }
  void skip_ws() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  std::string word() {
    size_t b = pos_;
    while (pos_ < s_.size() && std::isalpha(static_cast<unsigned char>(s_[pos_]))) ++pos_;
    return s_.substr(b, pos_ - b);
  }
  std::string where(size_t at) const {
    size_t line = 1, col = 1;
    for (size_t i = 0; i < at && i < s_.size(); ++i) {
      if (s_[i] == '\n') {
        ++line;
        col = 1;
      } else {
        ++col;
      }
    }
    return "line " + std::to_string(line) + ", column " + std::to_string(col);
  }
  std::string found(size_t at) const {
    if (at >= s_.size()) return "end of input";
    std::string t = s_.substr(at, 12);
    for (char& c : t)
      if (c == '\n' || c == '\r' || c == '\t') c = ' ';
    return "'" + t + (at + 12 < s_.size() ? "...'" : "'");
  }
  [[noreturn]] void fail_not_wkt(const std::string& what) { fail_not_wkt(what, pos_); }
  [[noreturn]] void fail_not_wkt(const std::string& what, size_t at) {
    throw InputError(source_ + ": not WKT: " + what + " at " + where(at) + " (found " + found(at) +
                     ")");
  }
  [[noreturn]] void fail_empty(const std::string& what) {
    throw InputError(source_ + ": empty geometry (" + what +
                     "): a part or gripper needs at "
                     "least one polygon");
  }
  bool try_empty() {
    skip_ws();
    size_t save = pos_;
    if (upper(word()) == "EMPTY") return true;
    pos_ = save;
    return false;
  }
  bool accept(char c) {
    skip_ws();
    if (pos_ < s_.size() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!accept(c)) fail_not_wkt(std::string("expected '") + c + "'");
  }
  double number() {
    skip_ws();
    size_t b = pos_;
    size_t e = pos_;
    if (e < s_.size() && (s_[e] == '+' || s_[e] == '-')) ++e;
    // Words such as nan / inf / infinity are numbers to strtod; report them as non-finite.
    size_t w = e;
    while (w < s_.size() && std::isalpha(static_cast<unsigned char>(s_[w]))) ++w;
    if (w > e) {
      std::string kw = upper(s_.substr(e, w - e));
      if (kw == "NAN" || kw == "INF" || kw == "INFINITY")
        throw InputError(source_ + ": non-finite coordinate '" + s_.substr(b, w - b) + "' at " +
                         where(b));
      fail_not_wkt("expected a number", b);
    }
    // Plain decimal syntax only: digits, one point, optional exponent.
    size_t digits = 0;
    while (e < s_.size() && std::isdigit(static_cast<unsigned char>(s_[e]))) ++e, ++digits;
    if (e < s_.size() && s_[e] == '.') {
      ++e;
      while (e < s_.size() && std::isdigit(static_cast<unsigned char>(s_[e]))) ++e, ++digits;
    }
    if (digits == 0) fail_not_wkt("expected a number", b);
    if (e < s_.size() && (s_[e] == 'e' || s_[e] == 'E')) {
      size_t x = e + 1;
      if (x < s_.size() && (s_[x] == '+' || s_[x] == '-')) ++x;
      size_t xd = x;
      while (x < s_.size() && std::isdigit(static_cast<unsigned char>(s_[x]))) ++x;
      if (x == xd) fail_not_wkt("malformed exponent", b);
      e = x;
    }
    std::string tok = s_.substr(b, e - b);
    errno = 0;
    double v = std::strtod(tok.c_str(), nullptr);
    if (!std::isfinite(v))
      throw InputError(source_ + ": non-finite coordinate '" + tok + "' (overflows a double) at " +
                       where(b));
    pos_ = e;
    return v;
  }
  Ring ring() {
    expect('(');
    Ring r;
    do {
      Vec2 p;
      p.x = number();
      p.y = number();
      skip_ws();
      if (pos_ < s_.size() && s_[pos_] != ',' && s_[pos_] != ')')
        fail_not_wkt(
            "expected ',' or ')' after a coordinate pair (only 2-D coordinates are "
            "supported)");
      r.push_back(p);
    } while (accept(','));
    expect(')');
    // WKT rings repeat their first vertex at the end; the Ring type does not.
    if (r.size() > 1 && r.back().x == r.front().x && r.back().y == r.front().y) r.pop_back();
    return r;
  }
  Polygon polygon() {
    expect('(');
    Polygon poly;
    poly.outer = ring();
    while (accept(',')) poly.holes.push_back(ring());
    expect(')');
    return poly;
  }
};

void append_ring(std::string& out, const Ring& r) {
  char buf[64];
  out += '(';
  for (size_t i = 0; i <= r.size(); ++i) {
    if (r.empty()) break;
    const Vec2& p = r[i % r.size()];
    std::snprintf(buf, sizeof buf, "%.17g %.17g", p.x, p.y);
    if (i) out += ", ";
    out += buf;
  }
  out += ')';
}

void append_polygon(std::string& out, const Polygon& poly) {
  out += '(';
  append_ring(out, poly.outer);
  for (const Ring& h : poly.holes) {
    out += ", ";
    append_ring(out, h);
  }
  out += ')';
}

}  // namespace

Shape parse_wkt(const std::string& text, const std::string& source) {
  return WktParser(text, source).parse();
}

std::string to_wkt(const Shape& shape) {
  std::string out;
  if (shape.polygons.empty()) return "POLYGON EMPTY";
  if (shape.polygons.size() == 1) {
    out = "POLYGON";
    append_polygon(out, shape.polygons[0]);
    return out;
  }
  out = "MULTIPOLYGON(";
  for (size_t i = 0; i < shape.polygons.size(); ++i) {
    if (i) out += ", ";
    append_polygon(out, shape.polygons[i]);
  }
  out += ')';
  return out;
}

}  // namespace ebcs
