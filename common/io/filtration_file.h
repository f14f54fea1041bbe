#pragma once
// The filtration file (format "ebcs-filtration", docs/formats.md): one or more directions'
// simplex values and orders over one complex. The one owner of that layout.
#include <map>
#include <string>
#include <vector>

#include "common/cages/escape_carving.h"
#include "common/persistence/filtration.h"

namespace ebcs {

constexpr const char* kFiltrationFormat = "ebcs-filtration";
constexpr int64_t kFiltrationFormatVersion = 1;
// The value rule every filtration file holds (FiltrationValues::kCovered), recorded in its
// parameters and its content hash. "covered-inf": an edge or triangle that its balls cover
// whole is +inf (cover_bounds.h, kFullyCovered); files that say "covered" gave it its highest
// vertex potential, and are not reused (another rule, another content hash). "-walls": the
// edges and triangles the simplex certificate puts wholly in the collision space from their
// vertices' pair depths are +inf too (common/cages/certified_walls.h); "-axes": the
// certificate also has its separating-axes claim (simplex_certificate.h); "-pockets": so are
// the tetrahedra outside A closed by triangles of A or certified ones that it puts there
// (certified_walls.h). Files of the rules without ("covered-inf", "covered-inf-walls",
// "covered-inf-walls-axes") are not reused.
constexpr const char* kFiltrationValueRule = "covered-inf-walls-axes-pockets";
// What escape carving does, recorded (and hashed) with carve_cages when carving is on:
// "certified-axes-ways-in-1024": it also drops the parts of a simplex that the simplex
// certificate (with its separating-axes claim) puts wholly in the collision space, cuts the
// ways out below the level of the regions its search enters, and the ways in from where its
// search ends back to the cage, up to 1024 each time, within 100,000 carves per cage
// (common/cages/escape_carving.h). Files of other rules ("certified-ways-in-1024": no axes,
// 20,000 carves; "certified-ways-in": up to 64 ways in; "certified-ways": no ways in; none:
// balls only) are not reused.
constexpr const char* kCarvingRule = "certified-axes-ways-in-1024";

struct FiltrationFile {
  std::vector<Filtration> directions;
  // Escape carving (common/cages/escape_carving.h): the cages per direction it was asked for
  // (0: none; part of the content hash) and what it did in each direction (empty when 0).
  int carve_cages = kDefaultCarveCages;
  std::vector<CarveReport> carved;
  std::string complex_content_sha256;  // the complex these orders index
  int64_t threads = 0;
  std::string ebcs_version;  // the ebcs that wrote the file (provenance)
  std::map<std::string, double> timings;
};

// Identity of a filtration: the complex's content hash, the directions, the force and the
// escape carving asked for.
std::string filtration_content_sha256(const std::string& complex_content_sha256,
                                      const std::vector<double>& angles_deg, double force,
                                      int carve_cages);

void write_filtration(const std::string& path, const FiltrationFile& f);
// Reads every direction, or only direction `only` (index) when only >= 0 (the others are
// skipped, so a persistence run over many directions holds one order at a time).
FiltrationFile read_filtration(const std::string& path, int only = -1);
// The directions' angles and the complex hash, without reading the orders.
FiltrationFile read_filtration_header(const std::string& path);
// What the reader alone cannot check, once the file is known to be of `complex` (its
// complex_content_sha256 matches): direction k's value arrays have the complex's simplex
// counts, +inf exactly for the simplices in A, and every simplex's faces come before it in
// `order`. Throws InvalidValueError naming `path` and the dataset. Linear.
void check_filtration_matches(const std::string& path, size_t k, const Filtration& direction,
                              const Complex& complex);

}  // namespace ebcs
