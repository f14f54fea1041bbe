#pragma once
// The complex file (format "ebcs-complex", docs/formats.md): what ebcs-triangulate writes and
// the filtration and persistence stages read. The one owner of that layout.
#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "common/collision/certified_radius.h"
#include "common/complex/complex.h"
#include "common/io/embedded_geometry.h"

namespace ebcs {

constexpr const char* kComplexFormat = "ebcs-complex";
// 2: no tetrahedra/touches_outside (derivable from triangles/cofaces; no reader used it).
constexpr int64_t kComplexFormatVersion = 2;

struct ComplexFile {
  Complex complex;
  EmbeddedGeometry geometry;
  // Provenance: the content hash of the samples the complex was built from, and every
  // parameter of sampling and triangulation, as text.
  std::string samples_content_sha256;
  std::map<std::string, std::string> parameters;
  int64_t euler_whole = 0;  // whole periodic triangulation (samples + frame): 0
  int64_t hidden_samples = 0;
  int64_t frame_points = 0;
  double padding = 0;
  int64_t threads = 0;
  std::string ebcs_version;  // the ebcs that wrote the file (provenance)
  std::map<std::string, double> timings;
  // Rows of vertices, edges, triangles and tetrahedra as the file records them (read_*), and
  // whether `complex` holds the arrays: read_complex_header leaves them empty (false).
  std::array<int64_t, 4> recorded_rows{};
  bool arrays_read = true;
};

// Rows per dimension (vertices, edges, triangles, tetrahedra): the arrays' when read, else
// the counts the file records.
std::array<int64_t, 4> complex_rows(const ComplexFile& c);

// A hash of what a complex depends on, independent of file timestamps: the content hash of
// the samples and the triangulation parameters. Later stages compare it to decide reuse.
std::string complex_content_sha256(const ComplexFile& c);

// The radius rule the complex's samples were given (its recorded nu, eps, radius bound and
// theta scale, and the embedded part's rho), and their depth backend: what escape carving
// needs to certify balls of its own exactly as the samples' were. Throws InputError naming
// the missing parameter.
RadiusRule complex_radius_rule(const ComplexFile& c);
std::string complex_depth_backend(const ComplexFile& c);

void write_complex(const std::string& path, const ComplexFile& c);
ComplexFile read_complex(const std::string& path);
// The attributes, geometry and provenance only (what reuse checks and summaries need): no
// arrays are read, so it costs milliseconds where read_complex reads about 120 MB at 200k.
ComplexFile read_complex_header(const std::string& path);

}  // namespace ebcs
