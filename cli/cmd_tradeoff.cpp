// `demlab tradeoff SCENE [-o DIR] [--methods LIST] [--target-error E ...]
//                  [--measure M] [--repeats N] [--quick] [--at T] [--sample DT]
//                  [--inaccuracy error|warn]`
// Error against cost for every method over a ladder of steps; the Pareto
// front and the cheapest choice per target error (docs/tradeoff.md). A
// many-body scene goes to cli/tradeoff_many.cpp (its own measures).
#include "cli/commands.hpp"
#include "cli/tradeoff_many.hpp"
#include "common/budget.hpp"
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "studies/sweep.hpp"
#include "studies/tradeoff.hpp"
#include "studies/tradeoff_tangential.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace demlab::cli {
namespace {

struct Args {
    std::string scene;
    std::string dir;
    std::vector<std::string> methods;
    std::vector<double> targets;
    std::string measure;
    int repeats = 3;
    int max_rungs = studies::TradeoffOptions{}.max_rungs;
    double table_accuracy = studies::TradeoffOptions{}.table_accuracy;
    bool quick = false;
    bool past_reference = false;
    unsigned threads = 0;
    double at = 0, sample = 0;        // many-body scenes
    std::string inaccuracy = "error"; // many-body scenes: the reference's
    bool table_accuracy_given = false, at_given = false, sample_given = false, rungs_given = false,
         inaccuracy_given = false;
};

// A many-body scene: its measures, the reference as a point.
void run_many_body(const Args& a, const Scene& scene) {
    studies::ManyTradeoffOptions opt;
    opt.out_dir = a.dir.empty() ? "out/" + scene.name + "-tradeoff" : a.dir;
    opt.methods = a.methods;
    if (!a.targets.empty()) opt.targets = a.targets;
    if (!a.measure.empty()) opt.measure = studies::parse_many_measure(a.measure, "--measure");
    if (a.at_given && opt.measure != studies::ManyMeasure::position_at_t)
        throw InputError(fmt::format("--at: only with --measure position-at-T, not {}", a.measure));
    if (a.sample_given && opt.measure == studies::ManyMeasure::tangential)
        throw InputError("--sample: not with --measure tangential, which compares one state, at "
                         "end_time, with the frictional reference's rebound");
    if (a.sample_given && !(std::isfinite(a.sample) && a.sample > 0 && a.sample <= scene.end_time))
        throw InputError(fmt::format("--sample: expected an interval in (0, end_time {:g} s], "
                                     "got {}",
                                     scene.end_time, a.sample));
    opt.at = a.at;
    opt.sample = a.sample;
    opt.repeats = a.quick ? 1 : a.repeats;
    opt.past_reference = a.past_reference;
    opt.table_accuracy = a.table_accuracy;
    opt.reference.base.inaccuracy =
        a.inaccuracy == "warn" ? reference::Inaccuracy::warn : reference::Inaccuracy::error;
    if (a.rungs_given || a.quick) opt.max_rungs = a.quick ? std::min(a.max_rungs, 5) : a.max_rungs;
    tradeoff_many(scene, opt);
}

std::string point_text(const studies::TradeoffPoint& p) {
    return fmt::format("{} dt {:.3g} s ({:.3g} steps/collision), error {:.3g}, {:.4g} evals, "
                       "{:.3g} s",
                       p.method, p.dt, p.steps_per_collision, p.error, p.cost, p.wall_s);
}

void run(const Args& a) {
    if (!(a.table_accuracy >= 1e-9 && a.table_accuracy <= 0.1))
        throw InputError(fmt::format("--table-accuracy: expected a number in [1e-9, 0.1], got {}",
                                     a.table_accuracy));
    if (a.repeats < 1 || a.repeats > max_repeats)
        throw InputError(fmt::format("--repeats: expected an integer >= 1 (at most {}), got {}",
                                     max_repeats, a.repeats));
    if (a.max_rungs < 1 || a.max_rungs > 24)
        throw InputError(fmt::format("--max-rungs: expected 1 ... 24, got {}", a.max_rungs));
    const Scene scene = read_scene(a.scene);
    if (scene.detected) return run_many_body(a, scene);
    // a declared-pairs scene has no frictional engine or reference: this
    // throws the InputError that says why (frictionless, or declared pairs)
    if (a.measure == "tangential") studies::tangential_reference(scene, "--measure");
    for (const auto& [given, flag] : {std::pair{a.at_given, "--at"},
                                      {a.sample_given, "--sample"},
                                      {a.inaccuracy_given, "--inaccuracy"}})
        if (given)
            throw InputError(fmt::format("{}: only for many-body scenes ([[fill]]); {} declares "
                                         "its pairs",
                                         flag, a.scene));
    studies::TradeoffOptions opt;
    opt.out_dir = a.dir.empty() ? "out/" + scene.name + "-tradeoff" : a.dir;
    opt.methods = a.methods;
    if (!a.targets.empty()) opt.targets = a.targets;
    if (!a.measure.empty()) opt.measure = studies::parse_measure(a.measure, "--measure");
    opt.repeats = a.repeats;
    opt.quick = a.quick;
    opt.max_rungs = a.max_rungs;
    opt.past_reference = a.past_reference;
    opt.table_accuracy = a.table_accuracy;
    opt.threads = studies::checked_threads(a.threads, "--threads");
    const studies::TradeoffResult r = studies::run_tradeoff(scene, opt);

    int failed = 0;
    for (const auto& p : r.points)
        failed += p.failed();
    fmt::print("{}: {} points ({} failed), {} error, collision time estimate {:.4g} s; "
               "reference {:.4g} evals{}\n",
               r.scene, r.points.size(), failed, studies::to_string(r.measure), r.collision_time,
               r.reference_cost, r.reference_cached ? " (cached)" : "");
    for (const auto& c : r.choices) {
        if (!c.best) {
            fmt::print("  target {:g}: no method reaches it\n", c.target);
            continue;
        }
        fmt::print("  target {:g}: {}\n", c.target, point_text(r.points[*c.best]));
        if (c.runner_up)
            fmt::print("      runner-up {} (cost x{:.3g})\n", point_text(r.points[*c.runner_up]),
                       c.cost_ratio);
    }
    fmt::print("{}", studies::equal_accuracy_text(r.equal));
    for (const auto& m : r.methods)
        if (std::isfinite(m.finest_failure_dt))
            fmt::print("  {} fails ({}) at dt {:.3g} s and coarser steps it tried\n", m.method,
                       m.finest_failure_status, m.finest_failure_dt);
    if (!r.plot_message.empty()) fmt::print("  plot: {}\n", r.plot_message);
    fmt::print("  -> {}/tradeoff.csv, tradeoff.json, tradeoff.png\n", opt.out_dir);
}

} // namespace

void add_tradeoff_command(CLI::App& app) {
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "tradeoff", "Error against cost for every method and step on a scene: Pareto front, "
                    "cheapest choice per target error, work-precision plot");
    cmd->add_option("SCENE", args->scene, "scene file (TOML)")->required();
    cmd->add_option("-o,--output", args->dir, "output folder (default: out/<scene>-tradeoff)");
    cmd->add_option("--methods", args->methods, "methods, comma-separated (default: all)")
        ->delimiter(',');
    cmd->add_option("--target-error", args->targets,
                    "target relative errors (default: 1e-2 1e-3 1e-4 1e-5 1e-6)")
        ->delimiter(',');
    cmd->add_option("--measure", args->measure,
                    "position, restitution or overlap (default: position for multi-bounce "
                    "scenes, restitution or overlap for a single collision); many-body scenes: " +
                        studies::many_measure_names() +
                        " (default position-at-T; tangential: one frictional impact against "
                        "the frictional reference)");
    CLI::Option* at = cmd->add_option(
        "--at", args->at,
        "many-body scenes, --measure position-at-T: the time T, s (default: end_time)");
    CLI::Option* sample = cmd->add_option("--sample", args->sample,
                                          "many-body scenes: output interval of the reference and "
                                          "every run, s (default: the scene's)");
    cmd->add_option("--repeats", args->repeats, "wall-time repeats per point (median)")
        ->capture_default_str();
    CLI::Option* rungs =
        cmd->add_option("--max-rungs", args->max_rungs,
                        "steps t_c/2 ... t_c/2^N at most (t_c: collision time estimate; many-body "
                        "scenes: the reference's median episode duration, default 12)")
            ->capture_default_str();
    cmd->add_option("--threads", args->threads, "accuracy sweep threads (0: all cores)");
    CLI::Option* accuracy =
        cmd->add_option("--table-accuracy", args->table_accuracy,
                        "motion tables (table, table-strang): requested accuracy (default 1e-4)");
    CLI::Option* inaccuracy =
        cmd->add_option("--inaccuracy", args->inaccuracy,
                        "many-body scenes: a reference the solver cannot deliver to its stated "
                        "accuracy (the tangential dashpot's smoothing): error (exit 2), or warn "
                        "(used, with the warning on stderr and in tradeoff.json "
                        "reference.warnings)")
            ->check(CLI::IsMember({"error", "warn"}))
            ->capture_default_str();
    cmd->add_flag("--past-reference", args->past_reference,
                  "run every ladder to --max-rungs, past the reference's cost");
    cmd->add_flag("--quick", args->quick, "short ladder (at most 5 steps), one timing repeat");
    cmd->callback([args, at, sample, rungs, accuracy, inaccuracy] {
        args->inaccuracy_given = inaccuracy->count() > 0;
        args->at_given = at->count() > 0;
        args->sample_given = sample->count() > 0;
        args->rungs_given = rungs->count() > 0;
        args->table_accuracy_given = accuracy->count() > 0;
        run(*args);
    });
}

} // namespace demlab::cli
