// `demlab reference SCENE [-o DIR] [--rtol R] [--atol A] [--method adams|bdf|auto]
//                         [--sample DT] [--verify]`
// The event-driven reference solution of a scene: trajectory.csv,
// events.csv and summary.json (design.md contract) in DIR.
#include "cli/budget_flags.hpp"
#include "cli/commands.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/scene.hpp"
#include "reference/solver.hpp"
#include "studies/many_reference_folder.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

namespace demlab::cli {
namespace {

struct Args {
    std::string scene;
    std::string dir;
    double rtol = reference::Options{}.rtol;
    double atol = reference::Options{}.atol;
    std::string method = "auto";
    double sample = 0;
    bool verify = false;
    std::string inaccuracy = "error";
    bool sample_given = false;
    double skin = 0;
    std::string trajectory = "auto"; // many-body scenes: auto (up to 64 bodies), csv, none
    long max_events = reference::Options{}.max_events;
    double max_minutes = reference::ManyOptions{}.max_minutes;
    bool whole_components = false;
    BudgetFlags budget;
};

const char* method_name(reference::Method m) {
    switch (m) {
    case reference::Method::adams:
        return "adams";
    case reference::Method::bdf:
        return "bdf";
    case reference::Method::automatic:
        return "auto";
    }
    return "?";
}

std::string damping_name(const Contact& c) {
    for (const ParamSpec& p : law_info(c.law).params)
        if (p.damping) return std::string(p.name);
    return "damping";
}

nlohmann::json calibration_json(const Scene& scene,
                                const std::vector<reference::Calibration>& cals) {
    auto j = nlohmann::json::array();
    for (const auto& c : cals) {
        const Contact& ct = scene.contacts.at(static_cast<std::size_t>(c.contact));
        j.push_back({{"pair", {scene.bodies[ct.a].id, scene.id_b(ct)}},
                     {"law", law_name(ct.law)},
                     {"parameter", damping_name(ct)},
                     {"value", c.damping},
                     {"target_restitution", c.target_restitution},
                     {"achieved_restitution", c.achieved_restitution},
                     {"impact_speed", c.impact_speed},
                     {"speed_source", c.speed_source},
                     {"single_contact_solves", c.iterations}});
    }
    return j;
}

nlohmann::json estimate_json(const reference::ErrorEstimate& e, double wall_s) {
    return {{"method", "difference from a repeat solve at 100x tighter tolerances"},
            {"rtol", e.rtol},
            {"atol", e.atol},
            {"max_position", json_number(e.max_position)},
            {"max_velocity", json_number(e.max_velocity)},
            {"onset", json_number(e.onset)},
            {"separation", json_number(e.separation)},
            {"duration", json_number(e.duration)},
            {"t_max_overlap", json_number(e.t_max_overlap)},
            {"max_overlap", json_number(e.max_overlap)},
            {"max_overlap_rel", json_number(e.max_overlap_rel)},
            {"impact_speed", json_number(e.impact_speed)},
            {"rebound_speed", json_number(e.rebound_speed)},
            {"restitution", json_number(e.restitution)},
            {"episodes", e.episodes},
            {"episodes_repeat", e.episodes_repeat},
            {"episodes_match", e.episodes_match},
            {"wall_s", wall_s}};
}

nlohmann::json diagnostics_json(const reference::Diagnostics& d) {
    return {{"restarts", d.restarts},
            {"root_returns", d.root_returns},
            {"closest_approach_roots", d.closest_approach},
            {"rhs_past_root", d.rhs_past_root},
            {"boundary_decisions", d.boundary_decisions},
            {"method_switches", d.method_switches},
            {"persistent_contacts", d.persistent_contacts},
            {"bdf_time", d.bdf_time},
            {"refined_roots", d.refined_roots},
            {"warnings", d.warnings}};
}

constexpr double rtol_refused_above = 1e-3;

// The warning for an rtol looser than the default (empty when it is not).
std::string loose_rtol(const reference::Options& opt) {
    const reference::Options standard;
    if (opt.rtol <= standard.rtol) return {};
    return fmt::format("--rtol {:g} is looser than {:g}, the tolerance at which the reference's "
                       "stated accuracy ({:g} relative) holds; its results can be off by far more "
                       "(docs/reference-solver.md, Tolerances)",
                       opt.rtol, standard.rtol, standard.accuracy);
}

void run(const Args& a) {
    // Above 1e-3 CVODE's error test does not hold even a few digits
    // (docs/reference-solver.md), which no option makes a reference.
    if (!(a.rtol > 0 && a.rtol <= rtol_refused_above))
        throw InputError(fmt::format("--rtol: expected a number in (0, {:g}], got {}",
                                     rtol_refused_above, a.rtol));
    if (!(a.atol > 0 && std::isfinite(a.atol)))
        throw InputError(fmt::format("--atol: expected a number > 0, got {}", a.atol));
    if (!(std::isfinite(a.sample) && (a.sample > 0 || (a.sample == 0 && !a.sample_given))))
        throw InputError(fmt::format("--sample: expected a time step > 0 (s) (leave it out for "
                                     "the scene's), got {}",
                                     a.sample));
    const Scene scene = read_scene(a.scene);
    reference::Options opt;
    opt.rtol = a.rtol;
    opt.atol = a.atol;
    opt.method = a.method == "adams" ? reference::Method::adams
                 : a.method == "bdf" ? reference::Method::bdf
                                     : reference::Method::automatic;
    opt.sample_dt = a.sample;
    opt.max_memory = a.budget.memory_bytes();
    opt.inaccuracy =
        a.inaccuracy == "warn" ? reference::Inaccuracy::warn : reference::Inaccuracy::error;
    if (a.sample > 0 && a.sample > scene.end_time)
        throw InputError(fmt::format("--sample: {} s exceeds the scene's end_time {} s", a.sample,
                                     scene.end_time));
    if (!(a.max_events > 0))
        throw InputError(fmt::format("--max-events: expected a count > 0, got {}", a.max_events));
    if (!(a.skin >= 0 && std::isfinite(a.skin)))
        throw InputError(fmt::format("--skin: expected a length >= 0 (m), got {}", a.skin));
    opt.max_events = a.max_events;
    const std::string dir = a.dir.empty() ? "out/" + scene.name + "-reference" : a.dir;
    if (scene.detected) {
        if (opt.method == reference::Method::bdf)
            throw InputError("--method bdf: the many-body reference integrates its clusters with "
                             "Adams (a dense BDF Jacobian of a large cluster does not fit); give "
                             "adams or auto");
        if (a.verify)
            throw InputError("--verify: not available for a many-body scene yet; compare two "
                             "solves at different --rtol (docs/many-reference.md)");
        const std::string loose = loose_rtol(opt);
        if (!loose.empty() && opt.inaccuracy == reference::Inaccuracy::error)
            throw InputError(loose + "; `--inaccuracy warn` accepts it with this as a warning");
        reference::ManyOptions mo;
        mo.base = opt;
        mo.skin = a.skin;
        if (!(a.max_minutes > 0 && std::isfinite(a.max_minutes)))
            throw InputError(
                fmt::format("--max-minutes: expected minutes > 0, got {}", a.max_minutes));
        mo.max_minutes = a.max_minutes;
        mo.split = !a.whole_components;
        studies::write_many_reference(scene, mo, dir, "adams", a.trajectory);
        return;
    }
    if (a.trajectory != "auto")
        throw InputError(fmt::format("--trajectory {}: only for many-body scenes ([[fill]]); {} "
                                     "declares its pairs and always writes trajectory.csv",
                                     a.trajectory, a.scene));
    check_output_folder(dir, "-o");
    // summary.json marks a complete folder: an old one must not survive a failed run.
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(dir) / "summary.json", ec);

    reference::Report report;
    // Looser than the default the stated accuracy was measured at: like any
    // quantity the solver cannot deliver to it, an error unless
    // --inaccuracy warn (then a warning in summary.json and on stderr).
    const std::string loose = loose_rtol(opt);
    if (!loose.empty() && opt.inaccuracy == reference::Inaccuracy::error)
        throw InputError(loose + "; `--inaccuracy warn` accepts it with this as a warning");
    const Result r = reference::solve(scene, opt, &report);
    if (!loose.empty())
        report.diagnostics.warnings.insert(report.diagnostics.warnings.begin(), loose);
    nlohmann::json summary = summary_json(scene, r);
    summary["command"] = "reference";
    summary["solver"] = {{"integrator", "SUNDIALS CVODE, event-driven"},
                         {"method", method_name(opt.method)},
                         {"rtol", opt.rtol},
                         {"atol", opt.atol},
                         {"error_norm", opt.max_norm ? "max" : "rms"},
                         {"sample_interval", opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt},
                         {"diagnostics", diagnostics_json(report.diagnostics)}};
    summary["calibration"] = calibration_json(scene, report.calibrations);
    if (a.verify) {
        const auto t0 = std::chrono::steady_clock::now();
        const reference::ErrorEstimate e = reference::estimate_error(scene, opt, r);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        summary["estimated_error"] = estimate_json(e, wall);
    }
    write_result(dir, scene, r, summary);
    for (const std::string& w : report.diagnostics.warnings)
        fmt::print(stderr, "warning: {}\n", w);
    fmt::print("{}: {} contact episodes, {} events, {} steps, {} rhs evaluations, {:.3g} s -> {}\n",
               scene.name, r.episodes.size(), r.events.size(), r.cost.steps, r.cost.rhs_evals,
               r.cost.wall_s, dir);
}

} // namespace

void add_reference_command(CLI::App& app) {
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "reference", "Event-driven reference solution of a scene (SUNDIALS CVODE, roots at every "
                     "contact onset, maximum overlap and separation)");
    cmd->add_option("SCENE", args->scene, "scene file (TOML)")->required();
    cmd->add_option("-o,--output", args->dir, "output folder (default: out/<scene>-reference)");
    cmd->add_option("--rtol", args->rtol,
                    "relative tolerance of CVODE, at most 1e-3; looser than the default only "
                    "with --inaccuracy warn")
        ->capture_default_str();
    cmd->add_option("--atol", args->atol,
                    "absolute tolerance, relative to each component's scale (contact radius, "
                    "speed scale)")
        ->capture_default_str();
    cmd->add_option("--method", args->method,
                    "adams, bdf, or auto (Adams; BDF while a contact is persistent)")
        ->check(CLI::IsMember({"adams", "bdf", "auto"}))
        ->capture_default_str();
    CLI::Option* sample = cmd->add_option("--sample", args->sample,
                                          "output sample interval, s (default: the scene's)");
    add_budget_flags(cmd, args->budget, false);
    cmd->add_option("--max-events", args->max_events,
                    "budget: at most this many contact events (onsets, maxima, separations); a "
                    "scene that needs more stops with exit 2 naming this flag")
        ->capture_default_str();
    cmd->add_option("--skin", args->skin,
                    "many-body scenes: the reach beyond contact within which pairs are watched, "
                    "m (default 0.05 x the smallest radius)");
    cmd->add_option("--max-minutes", args->max_minutes,
                    "many-body scenes: budget, minutes of the project's 2-core machine as "
                    "estimated from the run's counts; a run that reaches it or is projected to "
                    "stops with exit 2 saying what fits")
        ->capture_default_str();
    cmd->add_flag("--whole-components", args->whole_components,
                  "many-body scenes: integrate each candidate component whole instead of "
                  "splitting it into parts that cannot touch in a window (for measurement)");
    cmd->add_option("--trajectory", args->trajectory,
                    "many-body scenes: trajectory.csv auto (up to 64 bodies), csv (always: "
                    "`demlab run --reference` needs it), none")
        ->check(CLI::IsMember({"auto", "csv", "none"}))
        ->capture_default_str();
    cmd->add_flag("--verify", args->verify,
                  "also solve at 100x tighter tolerances and report \"estimated_error\"");
    cmd->add_option("--inaccuracy", args->inaccuracy,
                    "a quantity the solver cannot deliver to its stated accuracy (1e-10): "
                    "error (exit 3), or warn (the result, with the message on stderr and in "
                    "summary.json solver.diagnostics.warnings)")
        ->check(CLI::IsMember({"error", "warn"}))
        ->capture_default_str();
    cmd->callback([args, sample] {
        args->sample_given = sample->count() > 0;
        run(*args);
    });
}

} // namespace demlab::cli
