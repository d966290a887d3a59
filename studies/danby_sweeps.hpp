// The four sweeps of the Danby study (physics.md, Danby Figs. 3-8): every
// point is one fixed-step run of the binary collision (danby_collision.hpp)
// with one scheme, resolution a = t_c / dt and free-motion fraction N_FM,
// scored against the exact contact. Points run in parallel
// (studies::parallel_for); a point whose run fails keeps its message.
#pragma once
#include "common/trajectory.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "studies/danby_collision.hpp"
#include "studies/danby_fit.hpp"
#include "studies/run_point.hpp"

#include <optional>
#include <string>
#include <vector>

namespace demlab::studies::danby {

enum class Sweep { dt, nfm, alpha, restitution };
const char* to_string(Sweep s);
/// Throws InputError naming --sweep and the valid choices.
Sweep parse_sweep(const std::string& name);

struct SweepOptions {
    Sweep sweep = Sweep::dt;
    std::vector<std::string> methods; // empty: every classic scheme
    int points = 0;                   // 0: the sweep's default
    bool quick = false;               // a coarse version for tests
    unsigned threads = 0;             // 0: all cores
    int free_steps = default_free_steps;
    std::vector<double> nfms; // dt, alpha, restitution sweeps: N_FM values (default 0, 0.5)
    double beta = 0.5;        // damped cases: damping exponent (0.5: Kuwabara-Kono)
    dem::Options engine;      // start-up, restart, Newton settings
    reference::Options reference;
};

/// The classic schemes of the engine (every registered scheme but the
/// table method, whose names start with "table"), in registry order.
std::vector<std::string> classic_schemes();
/// Checks names against dem::find_scheme (InputError naming --methods).
std::vector<std::string> resolve_methods(const std::vector<std::string>& names);

/// One point of a sweep.
struct Point {
    std::string method;
    int nominal_order = 0;
    int case_index = 0; // into SweepResult::cases
    double a = 0;       // resolution t_c / dt
    double nfm = 0;
    // results
    double dt = 0;
    double epsilon = nan;           // (x_max,num - x_max,exact) / delta_max
    double restitution = nan;       // numerical
    double restitution_error = nan; // numerical - exact
    double duration_error = nan;    // (num - exact) / exact
    Cost cost;
    // numerical_error, episode_mismatch (not one episode), non_finite (no
    // maximum overlap) or no_separation; written as "failed: " + message.
    PointOutcome outcome;
    // The energy/rebound check (dem/blowup.hpp) failed: the point is kept
    // (the sweep maps accuracy up to instability), its status says so.
    std::string unstable;
    bool ok() const { return outcome.ok(); }
};

/// One physical case of a sweep (elastic alpha, or damped e).
struct Case {
    Collision collision;
    Exact exact;
};

/// A fitted series: one scheme, case and N_FM across resolutions.
struct SeriesFit {
    std::string method;
    int nominal_order = 0;
    int case_index = 0;
    double nfm = 0;
    std::vector<OrderFit> fits; // "all", "low-a", "high-a"
};

struct SweepResult {
    Sweep sweep = Sweep::dt;
    std::vector<Case> cases;
    std::vector<Point> points;
    std::vector<SeriesFit> fits;     // dt and alpha sweeps
    double reference_accuracy = nan; // measured (damped references), relative
    double fit_floor_elastic = 0, fit_floor_damped = 0, fit_ceiling = 0;
    double split_a = 50; // low-a / high-a boundary of the piecewise fits
    double wall_s = 0;
};

/// Runs a sweep (the reference solver only for damped cases).
SweepResult run_sweep(const SweepOptions& opt);

/// The two cases of the dt and N_FM sweeps: elastic Hertz and damped e = 0.8.
std::vector<Case> standard_cases(const SweepOptions& opt);
/// Runs r.points in parallel against r.cases (the sweep's last stage).
void run_points(SweepResult& r, const SweepOptions& opt);

/// Runs one point (its case given): builds the scene, runs the engine,
/// scores the single contact episode. Never throws for a run's failure
/// (the message goes into `failure`); throws InputError for a bad method.
void run_point(Point& p, const Case& c, const dem::Options& engine, int free_steps);

/// The resolutions of the dt sweep: `n` values log-spaced over [lo, hi].
std::vector<double> log_spaced(double lo, double hi, int n);

/// Fits the points of one series (same method, case and N_FM).
SeriesFit fit_series(const SweepResult& r, const std::string& method, int case_index, double nfm);

} // namespace demlab::studies::danby
