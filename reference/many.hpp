// The event-driven reference for many-body scenes (Scene::detected: [[fill]]
// blocks, contacts by detection), with friction (Coulomb springs, the
// tangential dashpot under Inaccuracy::warn, rolling resistance).
// docs/many-reference.md.
//
// Time is cut into windows. At the start of each the bodies' candidate
// pairs (centre distance < R + skin, and bodies within r + skin of a wall)
// are found with a cell grid, and the bodies fall into components joined by
// candidate pairs. The window is short enough that no body moves more than
// skin / 2 in it (a bound from each component's energy), so a pair that is
// not a candidate cannot touch before it ends and the components are
// independent. Each component is split further into parts that cannot
// touch each other within the window (bodies joined by contacts, and what
// the parts' energy bounds could bring into reach: ManyRun::split). A part
// with a contact, or with a candidate pair whose closed-form free flight
// (relative motion of two free bodies under the same gravity is linear; a
// body against a plane is a quadratic) touches in the window, is a
// cluster: a sub-scene integrated by its own CVODE with the few-body
// reference's model (reference/hybrid.hpp) and the same event handling
// (roots, modes from the state, guards, refinement). Every other body flies
// in closed form from its last anchor and costs nothing per window.
#pragma once
#include "common/scene.hpp"
#include "common/trajectory.hpp"
#include "reference/solver.hpp"

#include <functional>
#include <string>
#include <vector>

namespace demlab::reference {

struct ManyOptions {
    Options base;    // rtol, atol, max_steps (per CVode call), max_events, sample_dt
    double skin = 0; // m; 0: 0.05 x the smallest radius (docs/many-reference.md, "Skin")
    bool keep_trajectory = true;
    bool keep_episodes = true;
    // Components split into parts that cannot touch within a window (the
    // bodies joined by contacts, and whatever could close a gap to them):
    // false integrates every component with a possible contact whole.
    bool split = true;
    // The budget: the run stops (InputError naming --max-minutes) when its
    // cost estimated from its counts reaches this, or is projected to
    // (reference/many_budget.hpp); <= 0: no budget.
    double max_minutes = 60;
    // Contacts with a tangential dashpot: slip ends where the slip speed
    // |u| falls to this fraction of the velocity scale (the largest initial
    // speed or sqrt(2 |g| r_max)), the root of a slip -> stick that has no
    // sign change (docs/many-reference.md, "The tangential dashpot").
    double stick_speed = 1e-10;
};

/// Energies of the whole scene at a sample (energy.csv, as the engine's).
struct ManyEnergy {
    // kinetic: translation; rotational: spins (frictional scenes); elastic:
    // the normal laws' energy and the springs' 1/2 kt(x) |s|^2
    double t = 0, kinetic = 0, rotational = 0, gravity = 0, elastic = 0, dissipated = 0;
    long contacts = 0;
};

struct ManyCounts {
    long windows = 0;         // candidate searches (window starts)
    long clusters = 0;        // cluster integrations (window x cluster)
    long continued = 0;       // of them, clusters continued from the last window (same CVODE)
    long cluster_bodies = 0;  // summed over cluster integrations
    long largest_cluster = 0; // bodies
    long events = 0;          // onsets, maxima, separations
    long restarts = 0, root_returns = 0, zero_root_restarts = 0, guarded_boundaries = 0;
    long guarded_rates = 0; // restarts of a free pair at its closest approach (Pair::rate_guard)
    long refined_roots = 0;
    long friction_switches = 0; // stick -> slip, slip -> stick, truncations, unloading
    double steps = 0;           // CVODE steps of every cluster (many_budget.hpp)
    double body_steps = 0;      // CVODE steps x the cluster's bodies, summed
    double body_windows = 0;    // windows x bodies (the candidate grid's work)
    double skin = 0;
    bool frictional = false; // the budget's step cost (many_budget.hpp)
};

struct ManyReport {
    std::vector<ManyEnergy> energy;
    ManyCounts counts;
    long episodes = 0, open = 0; // completed and still open at the end
    // Frictional scenes: every body's angular velocity at end_time, and the
    // work of all normal and all tangential contact forces on the bodies
    // (integrated with the state: the energy balance is kinetic +
    // rotational + gravity's potential - the works = its initial value).
    std::vector<Vec3> spin;
    double work_normal = 0, work_tangential = 0;
    // What the solve could not deliver to the stated accuracy, accepted
    // under Inaccuracy::warn (summary.json solver.diagnostics.warnings).
    std::vector<std::string> warnings;
};

/// Solves a many-body scene (rules calibrated first: calibrate_rules).
/// Throws InputError for a tangential dashpot or rolling resistance unless opt.base.inaccuracy is
/// warn (keys 'tangential_damping', 'rolling_mu': a stated smoothing each, below the reference's
/// accuracy; with warn they are ManyReport::warnings), a budget that would be
/// exceeded (--max-events) or a cluster that spans a periodic box, and
/// NumericalError (time, bodies) on a CVODE failure.
Result solve_many(const Scene& scene, const ManyOptions& opt, ManyReport* report);

/// `law` with its damping calibrated to restitution e at impact speed
/// `speed` on a head-on pair of unit spheres: how a detected rule's target
/// and LAMMPS's `pair_coeff ... restitution` get their damping (for tsuji,
/// the only law they allow it for, the restitution depends on the damping
/// alone). What was found goes to `out` when given.
Law calibrate_unit_pair(const Law& law, double e, double speed, const Options& opt,
                        Calibration* out = nullptr);

/// One rule's calibration (ContactRule::where names the rule).
struct RuleCalibration {
    std::string rule;
    Calibration calibration;
};

/// The scene with every rule's target restitution turned into its damping,
/// calibrated on one unit pair (tsuji, whose restitution depends on the
/// damping alone, is the only law the reader allows targets for on rules);
/// what was calibrated goes to `record` when given. Both the many-body
/// engine's run and the many-body reference calibrate through this.
Scene calibrate_rules(Scene scene, const Options& opt,
                      std::vector<RuleCalibration>* record = nullptr);

} // namespace demlab::reference
