// The event-driven reference solver (SUNDIALS CVODE). Public API used by
// the command line, the studies, tradeoff and regress.
#pragma once
#include "common/scene.hpp"
#include "common/trajectory.hpp"

#include <string>
#include <vector>

namespace demlab::reference {

enum class Method { adams, bdf, automatic };

/// What a quantity the solver cannot resolve to `Options::accuracy` does.
/// Revision of the solver's numerics: bumped by every change that moves
/// reference results (not only the version), so caches of reference results
/// (`demlab regress`'s) never serve a solution of an older solver.
/// 2: overlap kept as its own basis, per-contact tolerances, root refinement.
/// 3: the Tsuji and Kuwabara-Kono forces from square roots, not pow (results
///    move at rounding level).
inline constexpr int solver_revision = 3;

enum class Inaccuracy { error, warn };

struct Options {
    // 1e-13 keeps every closed-form test within 1e-10 (1e-12 does not for
    // alpha = 1/2 and Tsuji contacts, whose forces are singular at x = 0;
    // docs/reference-solver.md).
    double rtol = 1e-13;
    // Relative to per-component scales (displacements: the body's smallest
    // contact radius, in contact 10x the episode's estimated maximum overlap
    // if smaller; velocities: a speed scale): Model::tolerance_scales.
    double atol = 1e-15;
    Method method = Method::automatic;
    double sample_dt = 0; // 0: the scene's sample interval
    // Limits. CVODE's default of 500 steps per call is
    // far too few for a long persistent contact; a limit stays so that a
    // run-away solve ends with a message instead of running for ever.
    long max_steps = 10'000'000;        // steps per CVode call (between outputs/events)
    long max_events = 1'000'000;        // onset/max/separation events in one run
    bool closest_approach_roots = true; // false only to show the trap they close (tests)
    bool max_norm = true; // error test in the weighted max norm (false: CVODE's RMS norm)
    // The stated accuracy (relative, on maximum overlap,
    // duration and restitution). An episode whose duration cannot be
    // represented that well (two absolute times in double precision) throws
    // NumericalError naming the contact, the time and the achieved bound, or
    // with `warn` adds the same text to Diagnostics::warnings.
    double accuracy = 1e-10;
    Inaccuracy inaccuracy = Inaccuracy::error;
    // Newton refinement of contact roots and maximum overlaps (false only to
    // measure what it closes: CVODE's root tolerance, ~100 eps x local time).
    bool refine_roots = true;
    // Memory budget for the samples, bytes (0: half the machine's;
    // common/budget.hpp), checked before any sample is stored.
    double max_memory = 0;
};

/// What the solver did besides the result (tests check the traps with it).
struct Diagnostics {
    long restarts = 0;            // CVodeReInit calls after events or a method switch
    long root_returns = 0;        // CV_ROOT_RETURN from CVode
    long closest_approach = 0;    // free-pair closest-approach roots (no contact)
    long rhs_past_root = 0;       // rhs evaluations of a contact at negative overlap
    long boundary_decisions = 0;  // modes decided from derivatives (state exactly at a boundary)
    long method_switches = 0;     // automatic: Adams <-> BDF
    long persistent_contacts = 0; // contacts found persistent (overlap minimum inside an episode)
    double bdf_time = 0;          // simulated time spent with BDF, s
    long refined_roots = 0;       // roots and maxima moved by a Newton step
    // Degenerate roots (docs/reference-solver.md).
    long guarded_boundaries = 0;       // engagement roots offset at a restart (Pair::guard)
    long zero_root_restarts = 0;       // restarts because a root function was exactly 0 at a root
    std::vector<std::string> warnings; // Inaccuracy::warn: what missed Options::accuracy
};

/// A contact whose damping was calibrated to a target restitution.
struct Calibration {
    int contact = -1;
    double target_restitution = 0;
    double impact_speed = 0;
    double damping = 0; // the calibrated value of the law's damping parameter
    double achieved_restitution = 0;
    // Where the speed came from: "scene" (impact_speed
    // key), "first impact", or "default" (1 m/s: the pair never touched).
    std::string speed_source;
    int iterations = 0; // single-contact solves used by the root finding
};

/// The scene with every target-restitution contact's damping calibrated.
/// Scenes without targets come back unchanged.
Scene calibrate(const Scene& scene, const Options& opt, std::vector<Calibration>* report = nullptr);

/// A calibrated damping value (of the law's damping parameter) set on
/// contact `contact`: the one place a calibration is written into a scene
/// (calibrate, the caches' stored calibrations, `run --reference`).
void apply_calibration(Scene& scene, int contact, double damping);
/// The scene with stored calibrations applied (contact index, damping).
Scene with_calibration(const Scene& scene, const std::vector<std::pair<int, double>>& damping);

/// Solves the scene (calibrated first when needed). Throws NumericalError
/// naming the time, the bodies in contact and the CVODE flag on failure.
Result solve(const Scene& scene, const Options& opt);

/// The same, also reporting calibrations and diagnostics.
struct Report {
    std::vector<Calibration> calibrations;
    Diagnostics diagnostics;
};
Result solve(const Scene& scene, const Options& opt, Report* report);

/// Estimated error of a result, from a repeat solve at tolerances 100 times
/// tighter: per quantity the largest 2 |difference| + 16 eps |value| over
/// samples (positions, velocities) or episodes (docs/reference-solver.md).
struct ErrorEstimate {
    double rtol = 0, atol = 0; // tolerances of the repeat solve
    double max_position = 0;   // m, over samples and bodies
    double max_velocity = 0;   // m/s
    double onset = 0, separation = 0, t_max_overlap = 0, duration = 0; // s
    double max_overlap = 0;                                            // m
    double max_overlap_rel = 0;                 // relative to the episode's max overlap
    double impact_speed = 0, rebound_speed = 0; // m/s
    double restitution = 0;
    int episodes = 0, episodes_repeat = 0; // counts (an estimate needs them equal)
    bool episodes_match = true;
};
ErrorEstimate estimate_error(const Scene& scene, const Options& opt, const Result& result);

} // namespace demlab::reference
