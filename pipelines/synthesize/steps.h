#pragma once
// The steps a synthesis run shares with a multi-cell run (cells.h): its inputs, and the
// options it hands to the stage functions. One owner, so that a cell computes exactly what a
// run of its options computes.
#include "pipelines/synthesize/synthesize.h"
#include "stages/persistence/persistence_stage.h"
#include "stages/sample/sample_stage.h"

namespace ebcs {

struct Inputs {
  PartFrame part;
  PreparedShape gripper;
};

// Both shapes, read and validated (InputError naming the file).
Inputs read_inputs(const SynthesizeOptions& o);

// The sampling stage's options of a run.
SampleStageOptions sample_options(const SynthesizeOptions& o);

// The persistence stage's options of a run (refinement's rounds use them too).
PersistenceStageOptions persistence_options(const SynthesizeOptions& o);

// Warnings that help before the run (a part that cannot fit in the gripper at all), added to
// res.warnings.
void check_sizes(const SynthesizeOptions& o, const Inputs& in, SynthesizeResult& res);

}  // namespace ebcs
