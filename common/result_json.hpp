// The one JSON codec of a Result (trajectory.hpp): the reference caches
// store it, summary.json's "contacts" and "cost" use its episode and cost
// pieces, and reading an output folder back (dem/read_result.cpp) uses the
// same keys. Every field round-trips exactly: doubles are written with the
// shortest text that reads back to the same bits; NaN is null, +-infinity
// the strings "inf" and "-inf" (JSON has neither).
#pragma once
#include "common/trajectory.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace demlab::result_json {

/// A double as JSON: a number, null (NaN) or "inf" / "-inf".
nlohmann::json number(double x);

/// An episode's quantities by name ("onset", "separation", "max_overlap",
/// "t_max_overlap", "impact_speed", "rebound_speed", "restitution"), without
/// its pair (encode writes it as "pair": {"a", "b", "wall"}, summary.json as
/// the two ids).
nlohmann::json episode_fields(const Episode& e);
/// "wall_s", "steps", "force_evals", "rhs_evals", "jacobian_evals".
nlohmann::json cost_fields(const Cost& c);

nlohmann::json encode(const Result& r);

/// Reads what encode wrote. A missing, mistyped or inconsistent entry throws
/// InputError naming `file` and the key (e.g. "episodes[2].onset").
Result decode(const nlohmann::json& j, const std::string& file);

/// Decoding pieces, for readers of other layouts with the same keys: the
/// value at `key` of object `j` (missing: InputError naming file and
/// where + key; null: NaN).
double number_at(const nlohmann::json& j, const std::string& key, const std::string& file,
                 const std::string& where);
/// Fills the quantities of `e` from episode_fields' keys (not its pair).
void read_episode_fields(const nlohmann::json& j, Episode& e, const std::string& file,
                         const std::string& where);
Cost read_cost(const nlohmann::json& j, const std::string& file, const std::string& where);

} // namespace demlab::result_json
