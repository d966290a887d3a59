// Error kinds and the exit status each maps to (docs: design.md contract).
#pragma once
#include <stdexcept>
#include <string>

namespace demlab {

/// Bad input: scene file, flag, table file. The message names the file, the
/// key or flag and what was expected. Exit status 2.
struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// What kind of numerical failure a NumericalError is, so that a caller
/// (a study classifying its points) reads it instead of the message's words.
enum class NumericalKind {
    cvode_failure,      // a CVODE call returned an error flag (reference/sundials)
    blow_up,            // the engine's state became non-finite (dem/driver)
    energy_growth,      // the engine's energy or a rebound grew past the scene's (dem/blowup)
    newton,             // an implicit step's Newton iteration did not converge (dem/driver)
    table_out_of_range, // the table method left its normalised curve (dem/table_stepper)
    unresolvable_scale, // contact too short or too shallow for double precision (reference/scales)
    inaccuracy,         // a quantity not delivered to the stated accuracy (reference/run)
    event_limit,        // more contact events than Options::max_events (reference/run)
    overlap_limit,      // an overlap reached the radius sum (reference/run)
    non_finite_state,   // the reference solver's state became non-finite (reference)
    table_build,        // a normalised curve needs too many samples (reference/table_curve)
    calibration,        // no damping reaches the asked restitution (reference/calibrate, danby)
    left_domain,        // a body left a closed axis of the scene's box (dem/granular)
    missing_contact,    // the reference found no (ended) contact where a study needs one
    golden_band,        // study values outside their golden band (cli/cmd_study)
};

/// The kind's name, for tests and diagnostics (not written to any output).
constexpr const char* to_string(NumericalKind k) {
    switch (k) {
    case NumericalKind::cvode_failure:
        return "cvode_failure";
    case NumericalKind::blow_up:
        return "blow_up";
    case NumericalKind::energy_growth:
        return "energy_growth";
    case NumericalKind::newton:
        return "newton";
    case NumericalKind::table_out_of_range:
        return "table_out_of_range";
    case NumericalKind::unresolvable_scale:
        return "unresolvable_scale";
    case NumericalKind::inaccuracy:
        return "inaccuracy";
    case NumericalKind::event_limit:
        return "event_limit";
    case NumericalKind::overlap_limit:
        return "overlap_limit";
    case NumericalKind::non_finite_state:
        return "non_finite_state";
    case NumericalKind::table_build:
        return "table_build";
    case NumericalKind::calibration:
        return "calibration";
    case NumericalKind::left_domain:
        return "left_domain";
    case NumericalKind::missing_contact:
        return "missing_contact";
    case NumericalKind::golden_band:
        return "golden_band";
    }
    return "?";
}

/// Numerical failure: CVODE flag, blow-up, table out of range. The message
/// names the simulated time and the bodies involved; kind() says which
/// failure it is. Exit status 3.
struct NumericalError : std::runtime_error {
    NumericalError(NumericalKind kind, const std::string& what)
        : std::runtime_error(what), kind_(kind) {}
    NumericalKind kind() const { return kind_; }

private:
    NumericalKind kind_;
};

inline constexpr int exit_input_error = 2;
inline constexpr int exit_numerical_error = 3;

} // namespace demlab
