// `demlab tradeoff`: error against cost for every method over a ladder of
// steps on one scene, scored against the reference solver; the Pareto
// front, the cheapest choice per target error with its runner-up, and a
// work-precision plot. docs/tradeoff.md describes the outputs and the
// measured answers.
#pragma once
#include "common/score.hpp"
#include "reference/solver.hpp"
#include "studies/equal_accuracy.hpp"
#include "studies/pareto.hpp"
#include "studies/run_point.hpp"

#include <optional>
#include <string>
#include <vector>

namespace demlab::studies {

/// Error measures (all relative, so targets 1e-2 ... 1e-6 mean the same
/// thing on every scene):
///  position:    max over samples and bodies of |x - x_ref|, divided by the
///               largest maximum overlap of the reference's episodes (the
///               length the contacts resolve; the largest radius if none);
///  restitution: max over matched episodes of |e - e_ref| / e_ref;
///  overlap:     max over matched episodes of |x_max - x_max,ref| / x_max,ref.
enum class Measure { position, restitution, overlap };
const char* to_string(Measure m);
/// Throws InputError naming `flag` for anything else.
Measure parse_measure(const std::string& text, const std::string& flag);

struct TradeoffOptions {
    std::string out_dir;              // created; the reference is cached here
    std::vector<std::string> methods; // empty: every method the engine lists
    std::vector<double> targets = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    std::optional<Measure> measure; // empty: the scene's default (default_measure)
    int repeats = 3;                // wall-time repeats per point (median)
    bool quick = false;             // short ladder (max_rungs 5), one repeat
    int max_rungs = 14;             // steps t_c/2, t_c/4, ... t_c/2^max_rungs at most
    /// false: a ladder stops before the step whose cost would exceed the
    /// reference's; true: it runs to max_rungs (the classic schemes' costs
    /// at tight targets, to set against the table methods').
    bool past_reference = false;
    double instability = 1.0; // a relative error above this marks a point unstable
    unsigned threads = 0;     // accuracy sweep threads (0: all cores)
    reference::Options reference{};
    /// Motion tables (table, table-strang): requested accuracy. One table is
    /// built per step of the ladder (cached in out_dir/tables): 1e-4 takes
    /// about 2.5 s CPU per table on example 1, 1e-5 about 10-90 s.
    double table_accuracy = 1e-4;
    bool plot = true;
    bool verbose = true; // progress lines on stderr
};

/// One measured point. Its outcome: ok; failed: numerical_error (the engine
/// threw NumericalError), non_finite (the error is NaN or infinite),
/// unstable (error > instability, or the run's energy check marked it),
/// episode_mismatch (a per-episode measure whose episodes do not match the
/// reference's), unsupported (the method refused the scene: InputError, e.g.
/// a table law without a normal form). Written with StatusNames::plain.
struct TradeoffPoint {
    std::string method;
    double dt = 0;
    double steps_per_collision = 0; // collision time estimate / dt
    PointOutcome outcome;           // written as status_name(outcome) and outcome.message
    double error = nan;             // the chosen measure
    Errors errors{};
    long steps = 0, force_evals = 0, jacobian_evals = 0;
    double cost = 0;     // force_evals + jacobian_evals
    double wall_s = nan; // median of the serial repeats (ok points only)
    bool on_front = false;
    bool failed() const { return !outcome.ok(); }
};

/// Per method: where it first fails going to coarser steps.
struct MethodSummary {
    std::string method;
    int points = 0, ok = 0;
    double finest_failure_dt = nan; // smallest step of a failed point (NaN: none)
    std::string finest_failure_status;
    double coarsest_ok_dt = nan; // largest step of an ok point (NaN: none)
};

struct TradeoffResult {
    std::string scene;
    std::string scene_file;
    Measure measure = Measure::position;
    double collision_time = 0; // closed-form estimate used for the ladder, s
    double length_scale = 0;   // position measure's divisor, m
    double reference_cost = 0; // reference rhs evaluations x contacts
    double reference_wall_s = 0;
    bool reference_cached = false;
    int reference_episodes = 0;
    std::vector<TradeoffPoint> points;
    std::vector<std::size_t> front;      // by cost (evaluations)
    std::vector<std::size_t> front_wall; // by wall time
    std::vector<Choice> choices;         // one per target (evaluations)
    std::vector<MethodSummary> methods;
    std::vector<EqualAccuracyRow> equal; // per target: table against classic, interpolated
    std::string plot_message;
};

/// The default measure of a scene: position when the reference has more
/// than one episode; else restitution for a damped contact, overlap for an
/// elastic one.
Measure default_measure(const Scene& scene, const Result& reference);

/// Smallest closed-form collision time estimate over the scene's contacts
/// (free-flight impact speeds, common/impact_estimate.hpp); end_time / 100
/// when none can be estimated.
double collision_time_estimate(const Scene& scene);

/// Runs the whole trade-off and writes tradeoff.csv, tradeoff.json,
/// tradeoff.png (+ tradeoff-wall.png) and reference/ into opt.out_dir.
TradeoffResult run_tradeoff(const Scene& scene, const TradeoffOptions& opt);

/// The ParetoPoint view of the points (cost: evaluations, or wall time).
std::vector<ParetoPoint> pareto_points(const std::vector<TradeoffPoint>& points, bool wall);

} // namespace demlab::studies
