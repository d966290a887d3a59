// Reading a solver's output folder (design.md contract) back into a Result,
// so that `demlab run --reference DIR` can score against a reference written
// earlier without linking the reference solver.
#pragma once
#include "common/scene.hpp"
#include "common/trajectory.hpp"

#include <nlohmann/json_fwd.hpp>
#include <string>

namespace demlab::dem {

/// trajectory.csv and the "contacts" of summary.json in `dir`, matched to
/// the scene's bodies and contacts by id. Throws InputError naming the file
/// and what was expected (missing file, other bodies, unknown pair, a
/// summary written for a different scene file).
Result read_result(const std::string& dir, const Scene& scene);

/// A trajectory.csv whose header must name the scene's bodies in order
/// (InputError naming the file, the row and the column otherwise).
Trajectory read_trajectory(const std::string& file, const Scene& scene);

/// The parsed summary.json of `dir` (InputError when absent or malformed).
nlohmann::json read_summary(const std::string& dir);

} // namespace demlab::dem
