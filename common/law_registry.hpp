// The one registry of contact laws, generated from the law types' own
// parameter lists (laws.hpp, law_param.hpp). The scene reader, `demlab
// laws`, `scene check`, table identities, the regress contact hash and the
// restitution calibration all go through it; an unknown name is an error
// that lists the valid ones.
#pragma once
#include "common/laws.hpp"

#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace demlab {

/// A law parameter without its law type (for code that works by name).
struct ParamSpec {
    std::string_view name;        // key in the scene's [[contact]] table
    std::string_view unit;        // SI unit, e.g. "N/m^1.5"
    std::string_view description; // one line
    std::optional<double> default_value{};
    bool positive = true; // must be > 0 (otherwise >= 0)
    bool damping = false; // the parameter restitution calibration solves for
};

struct LawInfo {
    std::string_view name;    // "linear", "hertz", "power", ...
    std::string_view formula; // human-readable force law
    std::span<const ParamSpec> params;
    std::size_t index; // of the law type in Law
    /// Builds the law from validated parameter values (every param present,
    /// defaults filled in) and the end rule.
    Law (*make)(const std::map<std::string, double>& params, EndRule end);
    /// Parameter i (index into params) of a law of this type.
    double (*get)(const Law& law, std::size_t i);
    /// A copy of a law of this type with parameter i set to value.
    Law (*set)(const Law& law, std::size_t i, double value);
};

/// All registered laws, in a fixed order.
std::span<const LawInfo> law_registry();
/// nullptr when the name is unknown.
const LawInfo* find_law(std::string_view name);
/// The registry row of the law's type.
const LawInfo& law_info(const Law& law);
/// "linear, hertz, power, ..." for error messages.
std::string law_names();
/// "linear, tsuji, ...": the laws with a damping parameter.
std::string damped_law_names();

/// The law's parameters by name, in the order of its params list.
std::vector<std::pair<std::string_view, double>> law_params(const Law& law);

/// The damping parameter's value and a copy of the law with it replaced
/// (restitution calibration). Laws without damping parameter: nullopt/throw.
std::optional<double> damping_of(const Law& law);
Law with_damping(const Law& law, double value);

} // namespace demlab
