// `demlab tradeoff` on a many-body scene ([[fill]] blocks): every method over
// a ladder of steps, each run scored against the many-body reference
// (common/score_many.hpp) by one measure, against wall time; the reference
// is a point of the trade-off itself (its wall time and events), so the
// answer per target error says whether a fixed-step run is cheaper than
// solving the reference. docs/tradeoff.md, "Many-body scenes".
#pragma once
#include "common/scene.hpp"
#include "common/score_many.hpp"
#include "reference/many.hpp"
#include "studies/equal_accuracy.hpp"
#include "studies/pareto.hpp"
#include "studies/run_point.hpp"
#include "studies/tradeoff_tangential.hpp"

#include <optional>
#include <string>
#include <vector>

namespace demlab::studies {

/// The scores a many-body trade-off can rank by (all relative):
///  position-at-T:       max over bodies of |x - x_ref| at the output time
///                       nearest T (default end_time) / the overlap scale;
///  energy:              max over output times of |K - K_ref| and of
///                       |dissipated - dissipated_ref|, / the largest K_ref;
///  episode-restitution: median over matched episodes of |e - e_ref| / e_ref;
///  episode-overlap:     median over matched episodes, maximum overlap;
///  restitution:         largest relative difference of the 5/25/50/75/95%
///                       quantiles of the restitution distribution;
///  max-overlap:         the same for the maximum overlap;
///  coordination:        |Z - Z_ref| / Z_ref of the mean coordination number;
///  tangential:          a scene of one frictional impact only, against the
///                       frictional reference: the rebound's tangential
///                       velocity and spin error / the impact speed
///                       (tradeoff_tangential.hpp).
enum class ManyMeasure {
    position_at_t,
    energy,
    episode_restitution,
    episode_overlap,
    restitution,
    max_overlap,
    coordination,
    tangential
};
const char* to_string(ManyMeasure m);
/// The names above, comma-separated (for messages).
std::string many_measure_names();
/// Throws InputError naming `flag` for anything else.
ManyMeasure parse_many_measure(const std::string& text, const std::string& flag);
/// The measure of a score (NaN for tangential, which is not one of a score's).
double many_measure_of(const ManyErrors& e, ManyMeasure m, double at);

struct ManyTradeoffOptions {
    std::string out_dir;
    std::vector<std::string> methods; // empty: verlet se rk2 rk4 abm4 gear
    std::vector<double> targets = {1e-1, 1e-2, 1e-3, 1e-4, 1e-5};
    ManyMeasure measure = ManyMeasure::position_at_t;
    double at = 0;                // position-at-T: T, s (0: end_time)
    double sample = 0;            // output interval of the reference and every run (0: the scene's)
    int max_rungs = 12;           // 2, 4, ..., 2^max_rungs steps per collision at most
    int repeats = 1;              // wall-time repeats per point (median)
    bool past_reference = false;  // true: ladders run to max_rungs, past twice the reference's wall
    double table_accuracy = 1e-4; // the table methods' motion tables (cached in out_dir/tables)
    reference::ManyOptions reference{};
    bool plot = true;
    bool verbose = true;
};

struct ManyTradeoffPoint {
    std::string method;
    double dt = 0;
    double steps_per_collision = 0;
    PointOutcome outcome;
    double error = nan; // the chosen measure
    ManyErrors errors;
    TangentialErrors tangential{}; // --measure tangential only
    long steps = 0, force_evals = 0;
    double wall_s = nan;
    bool on_front = false;
};

struct ManyTradeoffResult {
    std::string scene, scene_file;
    ManyMeasure measure = ManyMeasure::position_at_t;
    double at = 0;             // position-at-T's T
    double collision_time = 0; // the reference's median episode duration, s
    double sample_interval = 0;
    // the reference as a point: its cost
    double reference_wall_s = 0;
    long reference_events = 0, reference_steps = 0, reference_episodes = 0;
    bool reference_cached = false;
    // what the reference was accepted with under --inaccuracy warn (the
    // dashpot's smoothing: reference/many.hpp); empty otherwise
    std::vector<std::string> reference_warnings;
    std::vector<ManyTradeoffPoint> points;
    std::vector<std::size_t> front;      // by wall time
    std::vector<Choice> choices;         // per target, by wall time
    std::vector<EqualAccuracyRow> equal; // per target: table against classic, interpolated
    std::string plot_message;
};

/// Runs the trade-off; writes reference/ (the folder `demlab reference
/// --trajectory csv` writes; reused when it is of the same scene, tolerances,
/// skin and sample interval), tradeoff.csv, tradeoff.json and tradeoff.png
/// into opt.out_dir.
ManyTradeoffResult run_many_tradeoff(const Scene& scene, const ManyTradeoffOptions& opt);

} // namespace demlab::studies
