// `demlab stability`: the numerical extremes of every scheme and the table
// method (docs/stability.md). Four measurements:
//  1. robustness at a = 2, 3, 5, 9 steps per collision on single collisions
//     and the bundled scenes: finite outputs, or a blow-up reported;
//  2. the largest stable step per scheme (smallest stable a), by a ladder
//     scan and bisection, on single collisions (elastic and damped) and on a
//     persistent linear oscillator (compared with linear stability theory);
//  3. sweeps of mass ratio, impact speed, stiffness, restitution (both end
//     rules) and alpha: error against closed forms and the reference solver;
//  4. energy drift of an elastic bouncing ball over many contacts.
#pragma once
#include "common/laws.hpp"
#include "common/scene.hpp"
#include "common/trajectory.hpp"
#include "studies/run_point.hpp"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace demlab::studies::stability {

/// One head-on collision without gravity: ball "A" (mass m, radius r)
/// moving at `speed` towards a wall "W" (mass_ratio 0), an immovable body
/// "B" (mass_ratio inf) or a body "B" of mass mass_ratio * m at rest.
/// The impact comes at t_i = 1.3183 t_c (t_c: the closed-form estimate),
/// the run ends at t_i + 3 t_c.
struct Collision {
    std::string name;
    Law law = Linear{1, 0, EndRule::overlap};
    double m = 1, radius = 1, speed = 1;
    double mass_ratio = 0;
};
Scene collision_scene(const Collision& c);
double effective_mass(const Collision& c);
/// The elastic part's collision time at the impact speed (closed form).
double collision_time(const Collision& c);

/// Closed-form restitution, maximum overlap and duration (linear and power
/// laws; NaN otherwise).
struct Exact {
    double restitution = nan, max_overlap = nan, duration = nan;
};
Exact collision_exact(const Collision& c);

/// What one engine run gave. Its status (written with StatusNames::by_kind):
/// ok, numerical_error (blow-up, newton: a Newton failure, numerical-error:
/// any other kind, e.g. the table method off its curve), unsupported
/// (InputError: the method refused the scene), non_finite (a NaN or
/// infinity in an output; never expected), no_separation (a single
/// collision whose last episode was still open at the end of the run).
struct Outcome : PointOutcome {
    double restitution = nan; // final relative normal speed / impact speed
    double max_overlap = nan; // first episode
    double duration = nan;    // first episode
    int episodes = 0;
    bool finite = true; // every output finite (NaN only where documented: open episodes)
    long steps = 0;
    double wall_s = 0;
    // The run's energy grew past what the scene supplies, or a contact
    // rebounded faster than its passive law allows (dem/blowup.hpp); the
    // run is kept (this study maps where that happens), status unchanged.
    std::string unstable; // why; empty when not
};
/// The status string of stability.csv / .json.
inline std::string stability_status(const PointOutcome& o) {
    return studies::status_name(o, StatusNames::by_kind);
}

/// Every number the run returned is finite, except the separation,
/// rebound and restitution of an episode still open at the end, and the
/// restitution of an episode without impact (in contact at t = 0).
bool outputs_finite(const Result& r);

/// Runs `method` on the scene with dt (table methods: tables built in
/// memory first); never throws for the engine's failures.
Outcome run_scene(const Scene& scene, const std::string& method, double dt, Result* out = nullptr,
                  const std::function<void(const Vec3& x, const Vec3& v, double t)>& observe = {});
/// The collision at a = t_c/dt steps per collision, restitution measured.
Outcome run_collision(const Collision& c, const std::string& method, double a);

/// Every method of the engine: the schemes (dem::schemes()), then the table
/// methods (dem::table_schemes()).
std::vector<std::string> all_methods();

// ---- 2. stability limits ---------------------------------------------------

/// A persistent linear contact: ball on a floor under gravity, never
/// leaving it, oscillating about the static overlap mg/k with damping
/// ratio zeta (test/oscillator form: omega = 2 pi, t_c = pi/omega = 0.5 s).
struct Oscillator {
    double zeta = 0;
    int periods = 100;
};

struct LimitCase {
    std::string name;
    bool oscillator = false;
    Collision collision{}; // when !oscillator
    Oscillator osc{};      // when oscillator
    /// undamped linear law: the theory's omega dt limit of each scheme applies
    bool linear_elastic = false;
};

struct Limit {
    std::string case_name, method;
    /// Smallest a such that every a' >= a tried is stable (a = t_c/dt).
    /// inf: unstable at every a tried; 0: stable at every a tried.
    double a_min = 0;
    double omega_dt = nan;        // pi / a_min (linear law: omega dt at the limit)
    double theory_omega_dt = nan; // linear stability limit on the imaginary axis (nan: none)
    int unstable_below = 0;       // rungs below a_min found stable (non-monotonic)
    std::string failure;          // how the rung just below a_min failed
    double wall_s = 0;
};

/// The stability criterion (documented in docs/stability.md):
///  collision: the run completes with finite outputs and the rebound energy
///    ratio e^2 exceeds the exact one by at most energy_tol;
///  oscillator: the oscillation energy, maximum over the last period, is at
///    most (1 + energy_tol) times its maximum over the first.
struct LimitOptions {
    double energy_tol = 0.01;
    double a_lo = 1, a_hi = 4096; // ladder a_lo * 2^(k/4) up to a_hi
    int bisections = 6;
};
/// Whether `method` is stable on the case at a; `why` gets the failure.
bool stable_at(const LimitCase& lc, const std::string& method, double a, const LimitOptions& opt,
               std::string* why = nullptr);
Limit find_limit(const LimitCase& lc, const std::string& method, const LimitOptions& opt);
/// Linear stability limit of omega dt for x'' = -omega^2 x (nan: none known;
/// 0: unstable at every step; inf: stable at every step).
double theory_limit(const std::string& method);

// ---- the whole study -------------------------------------------------------

struct Row { // one measured point of sections 1 and 3 (CSV row)
    std::string section, case_name, method;
    double a = nan, dt = nan;
    Outcome outcome;
    double restitution_ref = nan, max_overlap_ref = nan, duration_ref = nan;
    std::string ref_source; // "closed form", "reference solver", "reference solver failed: ..."
    double err_restitution = nan, err_max_overlap = nan, err_duration = nan; // relative
};

struct Drift { // section 4
    std::string method;
    double a = 0;
    long contacts_asked = 0, contacts = 0; // episodes reached
    double energy_rel = nan;               // (E_end - E_0) / E_0, E_0 = impact kinetic energy
    double per_contact = nan;              // energy_rel / contacts
    double wall_s = 0;
    PointOutcome outcome; // of the run (written with stability_status)
    std::string unstable; // Outcome::unstable of the run
};

struct Options {
    std::string out_dir = "out/stability";
    std::string scenes_dir = "data/scenes";
    std::vector<std::string> methods; // empty: all_methods()
    std::vector<double> a_values = {2, 3, 5, 9};
    double sweep_a = 50; // steps per collision of the parameter sweeps
    LimitOptions limits{};
    long drift_contacts = 1'000'000;
    double drift_a = 50;
    double drift_budget_s = 120; // per method: fewer contacts when the pilot says longer
    long reference_drift_contacts = 10'000;
    bool run_limits = true, run_robustness = true, run_sweeps = true, run_drift = true;
    unsigned threads = 0;
    bool verbose = true;
};

struct Study {
    std::vector<Row> rows;
    std::vector<Limit> limits;
    std::vector<Drift> drift;
};

Study run(const Options& opt);
std::vector<Row> robustness(const Options& opt);
std::vector<Limit> limits(const Options& opt);
std::vector<Row> sweeps(const Options& opt);
std::vector<Drift> drift(const Options& opt);

/// The bouncing ball of section 4: Hertz, under gravity, elastic; flight
/// about twice the contact time. Returns the scene for `contacts` bounces.
Scene bouncing_ball(long contacts);
Drift run_drift(const std::string& method, long contacts, double a);
Drift run_reference_drift(long contacts);

/// The printed tables and the files.
std::string text(const Study& s, const Options& opt);
void write(const Study& s, const Options& opt); // stability.csv, stability.json

} // namespace demlab::studies::stability
