// One point of a study: an engine run (and whatever scoring the study does
// with it) whose failures become a status instead of an exception. Every
// study (danby sweeps, stability, tradeoff, zhang-whiten, regress) runs its
// points through run_guarded / run_point and names the status it writes to
// CSV and JSON with status_name, the one place those strings are spelled.
#pragma once
#include "common/errors.hpp"
#include "common/trajectory.hpp"
#include "dem/engine.hpp"

#include <functional>
#include <string>

namespace demlab::studies {

enum class PointStatus {
    ok,
    numerical_error,  // the run threw NumericalError (its kind in PointOutcome::kind)
    non_finite,       // an output or the error measure is NaN or infinite
    unstable,         // the energy check marked the run, or its error is past the study's bound
    unsupported,      // the method refused the scene (InputError)
    episode_mismatch, // the run's contact episodes are not the ones the study compares
    no_separation,    // a single collision whose contact had not ended by the end of the run
};

/// How a point ended.
struct PointOutcome {
    PointStatus status = PointStatus::ok;
    NumericalKind kind = NumericalKind::cvode_failure; // meaningful for numerical_error only
    std::string message; // why it failed (when ok: "" or a study's note)
    bool ok() const { return status == PointStatus::ok; }
    void fail(PointStatus s, std::string why) {
        status = s;
        message = std::move(why);
    }
};

/// How a study spells its numerical errors: `plain` writes every kind as
/// "numerical-error" (tradeoff, zhang-whiten); `by_kind` writes "blow-up"
/// (blow_up, energy_growth) and "newton" apart from the rest (stability).
enum class StatusNames { plain, by_kind };

/// The status string of the study outputs: ok, numerical-error (by_kind:
/// blow-up, newton), non-finite, unstable, unsupported, episodes,
/// no-separation.
std::string status_name(const PointOutcome& o, StatusNames names = StatusNames::plain);

/// Runs `body` (a point's runs and scoring; it may mark the outcome failed)
/// and turns the engine's refusals into the outcome: NumericalError ->
/// numerical_error with its kind, InputError -> unsupported. Other
/// exceptions propagate.
PointOutcome run_guarded(const std::function<void(PointOutcome&)>& body);

/// One engine run under run_guarded: the result in `out` when it completed.
PointOutcome run_point(const Scene& scene, const dem::Options& opt, Result& out,
                       const dem::StepObserver& observe = {});

} // namespace demlab::studies
