#pragma once
// A multi-cell run (ebcs-synthesize --cells FILE): one part, gripper and sampling, several
// direction sets ("cells"), each with its own summary.json and cages.csv. The samples and the
// complex are made once, each distinct direction's filtration once and its persistence once
// per mode that a cell asks of it; every cell's files are then exactly those that a run of
// that cell's options into a folder of its own writes (the same code: summary.h), timings and
// reuse flags aside. This is what a sweep's small cells run as one job (docs/design.md,
// "Sweeps: jobs sized to the work").
//
// Uniform sampling only: refined samples depend on a cell's own directions, so a refined cell
// is a run of its own.
#include <string>
#include <vector>

#include "pipelines/synthesize/synthesize.h"

namespace ebcs {

struct CellRun {
  std::string out_dir;         // where the cell's summary.json and cages.csv go
  // Only the direction options are read (mode, direction, angles, directions, angle_limit,
  // center and which of them were given); everything else is the run's.
  SynthesizeOptions options;
};

struct CellsResult {
  std::vector<SynthesizeResult> cells;  // per cell, in the order given
  std::map<std::string, double> timings;  // the whole run's stage times (s)
  std::vector<std::string> warnings;
  // cells.json, also written into the run's folder: the stage files there (samples.h5,
  // complex.h5, filtration-d<k>.h5, cages-<mode>-d<k>.h5 per distinct direction k) and, per
  // cell, which of them a run folder of the cell would hold under which name.
  std::string manifest_json;
};

// `base`: the run's options (its out_dir is the run's folder for the stage files). Refuses
// (UsageError) refined sampling, no cell, two cells with one folder, and a cell whose
// directions do not fit its mode (validate_options). Every stage is computed (no reuse); the
// folder's earlier stage files are replaced.
CellsResult run_synthesis_cells(const SynthesizeOptions& base, const std::vector<CellRun>& cells);

// One line per cell: its folder, its best cage's escape energy and direction.
std::string cells_table(const CellsResult& result);

}  // namespace ebcs
