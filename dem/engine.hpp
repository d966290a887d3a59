// The fixed-step DEM engine. Public API used by the command line, the
// studies, tradeoff and regress.
//
// A run resolves the scene's laws and the scheme once (std::visit into a
// kernel templated on both), then steps with a fixed dt. How the parts fit
// and how to plug in another contact integrator (the table method): see
// dem/stepper.hpp. The schemes and their coefficients: docs/schemes.md.
#pragma once
#include "common/budget.hpp"
#include "common/scene.hpp"
#include "common/trajectory.hpp"

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace demlab::table {
struct TableSet;
}

namespace demlab::dem {

struct SchemeInfo {
    std::string_view name;
    int order;     // nominal order (global error ~ dt^order on smooth problems)
    int steps;     // steps of history (1 for one-step schemes); Gear: 3, see docs/schemes.md
    bool implicit; // solved by Newton's method with the contact Jacobian
    std::string_view description;
    std::string_view family = {}; // "runge-kutta", "splitting", "adams", "bdf", "gear", "table"
    int startup_steps = 0;        // steps taken by the start-up scheme before the method
    bool symplectic = false;      // energy bounded for conservative forces
    int evals_per_step = 1;       // force evaluations per step (implicit: per Newton iteration)
    /// Nominal order when the forces depend on positions only (no dashpot);
    /// 0: the same as `order`. Gear: 5 with its position coefficients.
    int order_position_forces = 0;
    int order_for(bool velocity_dependent) const {
        return velocity_dependent || order_position_forces == 0 ? order : order_position_forces;
    }
};

/// Every method `run` accepts, in a fixed order (the registry of schemes).
std::span<const SchemeInfo> schemes();
/// The table methods (family "table", dem/table_run.hpp),
/// listed apart from schemes() because they need Options::tables;
/// find_scheme and scheme_names include them.
std::span<const SchemeInfo> table_schemes();
const SchemeInfo* find_scheme(std::string_view name);
/// True for the table methods that read normalised curves (table-curve,
/// table-curve-strang); false for the motion-table ones and every other name.
bool table_uses_curves(std::string_view method);
/// "fe, se, rk2, ..." for error messages.
std::string scheme_names();

/// How a multistep scheme (ab2 ab4 abm4 bd2 bd4 gear) gets its first steps.
enum class Startup {
    rk4,       // RK4 steps (error far below the method's), then the method
    low_order, // the family's own lower orders: AB1..AB3, BDF1..BDF3,
               // Gear with zero higher derivatives (the textbook start)
};

/// When the schemes' history (multistep values, Gear's Nordsieck vector,
/// Verlet's stored force) is discarded and the start-up taken again.
enum class Restart {
    never,          // history carried through contact onsets and separations
    contact_change, // after every step at which a contact starts or ends
};

/// Gear's corrector coefficients (Allen & Tildesley 1987, Table E.2).
enum class GearVariant {
    automatic, // velocity-dependent when any contact law of the scene is damped
    position,  // c0 = 19/120: forces that depend on positions only
    velocity,  // c0 = 19/90: forces that depend on velocities too
};

/// What a run does when its energy grows past what the scene can supply, or
/// a contact rebounds faster than its passive law allows (dem/blowup.hpp).
enum class BlowUpCheck {
    error, // throw NumericalError (exit 3)
    mark,  // carry on; Result::unstable says why (studies that map stability)
};

struct Options {
    std::string method = "verlet";
    double dt = 0;        // s
    double sample_dt = 0; // 0: the scene's sample interval
    // implicit schemes
    double newton_tol = 1e-12; // relative, on the step's state increment
    int newton_max_iter = 20;
    // table method
    std::string table_cache; // folder for built tables ("" : default)
    Startup startup = Startup::rk4;
    Restart restart = Restart::never;
    GearVariant gear_variant = GearVariant::automatic;
    bool record_trajectory = true; // false: episodes, events and cost only
    // The tables of the table methods, one per
    // contact (dem/table_run.hpp); built or read by the caller, since dem/
    // cannot build them (reference/table_cache.hpp does).
    std::shared_ptr<const table::TableSet> tables;
    bool table_warnings = true; // print check_tables' warnings on stderr (studies collect them)
    // Resource budgets (common/budget.hpp), refused before the run.
    std::int64_t max_steps = default_max_steps; // steps of the run (--max-steps)
    double max_memory = 0;                      // bytes for samples; 0: half the machine's
    // Energy/rebound check (dem/blowup.hpp): fail the run, or mark it.
    BlowUpCheck blow_up = BlowUpCheck::error;
    bool progress = false; // a progress line on stderr when it is a terminal and the run is long
};

/// The state after one step, bodies in scene order (fixed bodies included).
struct StepView {
    long step; // 0: the initial state
    double t;  // step * dt
    std::span<const Vec3> x;
    std::span<const Vec3> v;
};
/// Called after every step (and once for the initial state).
using StepObserver = std::function<void(const StepView&)>;

/// Sample times of a run: k * sample_dt for k = 0, 1, ... while below
/// end_time (by more than 1e-12 relative), then end_time itself; the same
/// rule as the reference solver's.
using demlab::sample_times; // common/trajectory.hpp

/// Runs the scene (its contacts' laws must be fully specified: calibrate
/// target restitutions first with reference::calibrate). Throws InputError
/// for a bad choice, NumericalError for a blow-up or a Newton failure (step,
/// time and bodies named).
Result run(const Scene& scene, const Options& opt);
/// Same, calling `observer` after every step (for studies and tests that
/// need the step states themselves).
Result run(const Scene& scene, const Options& opt, const StepObserver& observer);

} // namespace demlab::dem
