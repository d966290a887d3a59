// The event loop of the reference solver (internal): integrates a scene
// from sample time to sample time, stopping at every root, switching pair
// modes from the state and restarting CVODE after each mode change.
#pragma once
#include "reference/hybrid.hpp"
#include "reference/solver.hpp"

#include <functional>

namespace demlab::reference::detail {

struct Hooks {
    /// Called at every onset before the restart (t, impact speed); may
    /// replace the pair's law (restitution calibration does).
    std::function<void(Model&, int pair, double t, double impact_speed)> on_onset;
    /// Ends the run at the first separation (single-contact problems).
    bool stop_at_first_separation = false;
    /// Checked after each event; true ends the run there.
    std::function<bool()> done;
};

/// Solves the scene as given (no calibration). The trajectory ends at the
/// last sample reached when a hook ends the run early.
Result integrate(const Scene& scene, const Options& opt, const Hooks& hooks,
                 Diagnostics* diag = nullptr);

/// The output sample times (common/trajectory.hpp: the engine's too).
using demlab::sample_times;

} // namespace demlab::reference::detail
