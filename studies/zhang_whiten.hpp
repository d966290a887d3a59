// `demlab study zhang-whiten`: the two examples of Zhang & Whiten (1998),
// section 6, run with their table method and with every classic scheme of
// the engine, each scored against the reference solver. Reproduces their
// Figs. 5-7 and 9-11 (displacement and displacement error against time),
// their timings as cost ratios measured side by side, and the comparison at
// equal accuracy against every other scheme. docs/zhang-whiten-reproduction.md
// sets the results beside the paper's.
#pragma once
#include "common/scene.hpp"
#include "common/score.hpp"
#include "common/trajectory.hpp"
#include "studies/run_point.hpp"

#include <string>
#include <vector>

namespace demlab::studies::zw {

struct Options {
    std::string out_dir = "out/study-zhang-whiten";
    std::string scenes_dir;  // folder of zhang_whiten_{1,2}.toml ("" : data/scenes)
    std::string table_cache; // "" : reference::default_cache_dir()
    double accuracy = 1e-5;  // motion tables' requested accuracy
    std::vector<int> examples = {1, 2};
    bool classic = true; // also every classic scheme over its step ladder
    int repeats = 3;     // wall-time repeats per run (median)
    bool plot = true;
    bool verbose = true;
};

/// One run of one method at one step on one example.
struct Run {
    std::string method;
    double dt = 0;
    double table_dt = 0;  // table methods: the tables' step (their Fig. 9 uses table_dt > dt)
    std::string role;     // "paper" (a run the paper reports), "ladder", "fig9"
    PointOutcome outcome; // ok | numerical_error | non_finite | unsupported (StatusNames::plain)
    Errors errors{};
    double max_error = nan;        // max |x - x_ref| over bodies and samples, m
    double max_error_before = nan; // the same before the example's multiple contact
    long steps = 0, force_evals = 0, jacobian_evals = 0;
    double wall_s = nan;             // median over repeats, the run only
    double table_build_s = 0;        // building the missing tables in this study
    double table_stored_build_s = 0; // the tables' own recorded build cost
    double table_accuracy = nan;     // measured accuracy of the tables used
    std::vector<std::string> warnings;
    // Error against time (one column per body), kept for the plotted runs.
    std::vector<double> t;
    std::vector<std::vector<double>> y, error; // [body][sample]: height, |x - x_ref|
    bool failed() const { return !outcome.ok(); }
};

/// The table run against the cheapest classic run reaching its accuracy.
struct Comparison {
    std::string against; // "fe" (force summation, as the paper) or "every classic scheme"
    std::string table_method;
    double table_dt = 0, table_error = nan, table_wall_s = nan, table_build_s = 0;
    long table_evals = 0;
    std::string classic_method; // "" : no classic run reached the table's error
    double classic_dt = 0, classic_error = nan, classic_wall_s = nan;
    long classic_evals = 0;
    double ratio_wall = nan;            // classic wall / table wall (run only)
    double ratio_wall_with_build = nan; // classic wall / (table wall + stored build)
    double ratio_evals = nan;           // classic evaluations / table evaluations
    // The classic cost at exactly the table's error, interpolated log-log
    // between the two ladder runs of a method that bracket it; the cheapest
    // method (wall time) of those compared.
    std::string interp_method;
    double interp_wall_s = nan, interp_evals = nan;
    double ratio_wall_interp = nan, ratio_evals_interp = nan;
};

struct Example {
    int number = 0;
    std::string scene_file;
    Scene scene;
    Result reference;
    double reference_wall_s = 0;
    /// First time two contacts of one body are active together (reference
    /// episodes); NaN when the example has none.
    double t_multiple = nan;
    /// Timing sensitivity after the multiple contact: the largest position
    /// change after t_multiple caused by moving the upper ball's start by
    /// `perturbation` metres, divided by the perturbation (reference runs).
    double perturbation = 1e-6;
    double sensitivity = nan;
    double envelope = 0; // the paper's error envelope, m (their Figs. 6 and 11)
    std::vector<Run> runs;
    std::vector<Comparison> comparisons;
};

struct StudyResult {
    std::vector<Example> examples;
    std::string plot_message;
};

/// The runs the study makes on example n (1 or 2), in order.
std::vector<Run> plan_runs(int example, bool classic);

/// The first time one body has two contacts open at once (NaN: never).
double first_multiple_contact(const Result& ref);

/// Max over bodies of |x - x_ref| per sample of `run` (reference interpolated).
std::vector<double> error_series(const Result& run, const Result& ref);

/// Runs the whole study; writes the outputs (zhang_whiten_output.cpp).
StudyResult run_study(const Options& opt);

/// Writes runs.csv, errors-exN.csv, zhang-whiten.json and the figures.
void write_outputs(const Options& opt, StudyResult& r);

/// The printed summary: the paper's runs of each example and the comparisons.
std::string summary_text(const StudyResult& r);

} // namespace demlab::studies::zw
