// ebcs-gripper: writes parametric gripper shapes (parallel jaw, disc fingers) as WKT.
#include <CLI/CLI.hpp>

#include <iostream>
#include <stdexcept>
#include <string>

#include "common/geometry/gripper_generator.h"
#include "common/geometry/shape_io.h"
#include "common/io/atomic_output.h"
#include "common/io/output_folder.h"
#include "common/util/cli.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Writes a parametric gripper (parallel jaw or disc fingers) as a WKT file in the "
      "gripper frame.",
      "ebcs-gripper"};
  ebcs::CommonOptions common;
  ebcs::add_common_options(app, common);
  app.require_subcommand(1);
  app.fallthrough();  // --quiet, --threads, --config also after the subcommand

  double jaw_width = 0, jaw_height = 0, opening = 0;
  std::string jaw_out;
  CLI::App* jaw = app.add_subcommand(
      "parallel-jaw",
      "Two axis-aligned rectangular jaws centred on y = 0 with their inner faces "
      "at x = -opening/2 and x = +opening/2");
  jaw->configurable();
  using ebcs::NumberRange;
  ebcs::number_option(
      jaw->add_option("--jaw-width", jaw_width, "Width of each jaw (x)")->required(),
      NumberRange::above(0));
  ebcs::number_option(
      jaw->add_option("--jaw-height", jaw_height, "Height of each jaw (y)")->required(),
      NumberRange::above(0));
  ebcs::number_option(
      jaw->add_option("--opening", opening, "Gap between the inner jaw faces")->required(),
      NumberRange::above(0));
  ebcs::path_option(app, jaw->add_option("-o,--output", jaw_out, "Output WKT file"))->required();

  double radius = 0, ring_radius = 0, phase = 0;
  int ring = 0, segments = ebcs::kDefaultDiscSegments;
  std::string centres_text, discs_out;
  CLI::App* discs = app.add_subcommand(
      "discs",
      "Disc fingers, each a regular polygon with its vertices on the circle (inscribed, "
      "so it never claims more collision than the true disc)");
  discs->configurable();
  ebcs::number_option(discs->add_option("--radius", radius, "Finger radius")->required(),
                      NumberRange::above(0));
  CLI::Option* centres_opt =
      discs->add_option("--centers,--centres", centres_text, "Finger centres \"x1,y1;x2,y2;...\"");
  CLI::Option* ring_opt = ebcs::number_option(
      discs->add_option("--ring", ring, "Number of fingers evenly spaced on a circle"),
      NumberRange::at_least(1).integer());
  CLI::Option* ring_radius_opt = ebcs::number_option(
      discs->add_option("--ring-radius", ring_radius, "Radius of the circle of finger centres"),
      NumberRange::at_least(0));
  CLI::Option* phase_opt = ebcs::number_option(
      discs->add_option("--phase", phase, "Angle of the first finger, degrees from +x (CCW)"),
      NumberRange::any());
  ebcs::number_option(discs->add_option("--segments", segments, "Polygon vertices per disc (>= 8)")
                          ->capture_default_str(),
                      NumberRange::at_least(8).integer());
  ebcs::path_option(app, discs->add_option("-o,--output", discs_out, "Output WKT file"))
      ->required();
  centres_opt->excludes(ring_opt);
  ring_opt->excludes(centres_opt);
  ring_opt->needs(ring_radius_opt);
  ring_radius_opt->needs(ring_opt);
  phase_opt->needs(ring_opt);

  return ebcs::run_cli(app, common, argc, argv, [&] {
    ebcs::Shape shape;
    std::string out;
    try {
      if (jaw->parsed()) {
        shape = ebcs::parallel_jaw(jaw_width, jaw_height, opening);
        out = jaw_out;
      } else {
        if (centres_opt->count() == 0 && ring_opt->count() == 0)
          throw CLI::ValidationError("discs", "give --centers or --ring with --ring-radius");
        auto centres = centres_opt->count() ? ebcs::parse_centres(centres_text)
                                            : ebcs::ring_centres(ring, ring_radius, phase);
        shape = ebcs::disc_fingers(radius, centres, segments);
        out = discs_out;
      }
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    // The generated polygons must pass the same checks as a gripper read from a file.
    ebcs::validate_and_orient(shape, "generated gripper");
    // A folder or an unwritable place: exit 2.
    ebcs::check_output_file("--output", out);
    ebcs::write_text_atomically(out, ebcs::to_wkt(shape) + "\n");
    if (!common.quiet)
      std::cerr << "ebcs-gripper: wrote " << out << " (" << shape.polygons.size() << " polygon"
                << (shape.polygons.size() == 1 ? "" : "s") << ")\n";
  });
}
