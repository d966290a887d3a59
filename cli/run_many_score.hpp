// `demlab run MANYSCENE --reference DIR`: the engine's run scored against a
// many-body reference folder (common/score_many.hpp); cli/run_many.cpp runs
// it, this reads the folder before the run and writes the score after.
#pragma once
#include "common/scene.hpp"
#include "common/score_many.hpp"
#include "studies/many_folder.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace demlab::cli {

/// The reference folder read and checked against the scene and the run's
/// samples before the run: InputError naming --reference (another scene, a
/// missing file) or --dt / --sample (sample times the run would not share
/// with the reference: the run samples at the step nearest each sample
/// time, so the step must divide the sample interval).
studies::ManyFolder read_many_reference(const std::string& dir, const Scene& scene, double dt,
                                        double sample_dt);

/// Scores the run, writes error.csv, error.png and observables.png into
/// `out_dir`, and returns summary.json's "error"; `line` gets the figures
/// for the run's message.
nlohmann::json write_many_score(const Scene& scene, const ManyRecord& run,
                                const studies::ManyFolder& ref, const std::string& out_dir,
                                std::string& line);

} // namespace demlab::cli
