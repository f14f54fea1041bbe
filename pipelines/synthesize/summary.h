#pragma once
// What ebcs-synthesize writes about a run: summary.json and cages.csv (docs/formats.md). One
// owner for both, used by a single run (run_synthesis) and by a multi-cell run
// (run_synthesis_cells), so that a cell's files are those a run of its options would write.
#include <string>

#include "common/io/complex_file.h"
#include "pipelines/synthesize/synthesize.h"

namespace ebcs {

// summary.json of a run with options `o` (resolved) over `complex`, from `res` (its cages,
// ranking, per-direction files, reuse, stage hashes, refinement record and timings).
std::string summary_json(const SynthesizeOptions& o, const ComplexFile& complex,
                         const SynthesizeResult& res);

// cages.csv: every listed cage of every direction, directions in rank order.
std::string cages_csv(const SynthesizeResult& res);

// The warning of a run in which no direction has a cage at or above u_t: why (weaker cages
// pruned by u_t, naming the best and --min-energy; voids without a free pose; no void at all),
// and what to change.
std::string no_cage_warning(const SynthesizeOptions& o,
                            const std::vector<DirectionCages>& directions);

}  // namespace ebcs
