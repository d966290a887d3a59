// Writers for the command-line contract (design.md): trajectory.csv,
// events.csv, summary.json. Every file is written to a temporary name and
// renamed when complete, so a failed run leaves nothing that looks complete.
#pragma once
#include "common/scene.hpp"
#include "common/score.hpp"
#include "common/trajectory.hpp"

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace demlab {

/// Writes `text` to path atomically (temp file in the same folder + rename).
void write_file_atomic(const std::string& path, const std::string& text);

std::string trajectory_csv(const Trajectory& t);
std::string events_csv(const Scene& scene, const std::vector<Event>& events);

/// The contract's summary: "contacts", "cost", plus scene/method info.
/// A double in summary.json and the other JSON outputs: JSON has no NaN or
/// infinity, so an undefined quantity is written as null.
nlohmann::json json_number(double x);
nlohmann::json summary_json(const Scene& scene, const Result& r);
nlohmann::json errors_json(const Errors& e);

/// Writes the three files (without trajectory.csv when `trajectory` is
/// false) into a fresh folder that then replaces dir as a whole
/// (StagedFolder): dir is always one run's.
void write_result(const std::string& dir, const Scene& scene, const Result& r,
                  const nlohmann::json& summary, bool trajectory = true);

} // namespace demlab
