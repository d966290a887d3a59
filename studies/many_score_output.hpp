// A many-body score (common/score_many.hpp) as files: summary.json's
// "error", error.csv (the error and the observables against time) and the
// plots of both.
#pragma once
#include "common/plot.hpp"
#include "common/score_many.hpp"

#include <nlohmann/json.hpp>
#include <string>

namespace demlab::studies {

/// The contract's keys of "error" (errors_json of the summary), and
/// "against_time", "episodes" and "observables" (docs/many-reference.md,
/// "Scoring many-body runs"). Figures that do not exist are null.
nlohmann::json many_errors_json(const ManyErrors& e);

/// error.csv: `t,max_position,rms_position,kinetic_run,kinetic_reference,
/// dissipated_run,dissipated_reference,coordination_run,
/// coordination_reference`, one row per common output time.
std::string many_error_csv(const ManyErrors& e);

/// error.png (position error against time, log scale, with the overlap
/// scale) and observables.png (kinetic and dissipated energy, coordination
/// number, run against reference) into `dir`; what happened, for messages.
std::string plot_many_errors(const ManyErrors& e, const std::string& dir, const std::string& title);

} // namespace demlab::studies
