// `demlab advise SCENE [--target-error E] [-o DIR] [--measure contact|restitution|overlap]
//                [--methods LIST] [--pilot-budget P] [--max-steps-per-contact A]
//                [--rayleigh-fraction F] [--hertz-fraction F] [--poisson-ratio NU]
//                [--no-check] [--threads N] [--inaccuracy error|warn]`
// The method and step that reach the target error at least cost for this
// scene's contacts, beside the usual rules (docs/advise.md).
#include "cli/commands.hpp"
#include "common/errors.hpp"
#include "common/output_folder.hpp"
#include "common/scene.hpp"
#include "studies/advise.hpp"
#include "studies/sweep.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace demlab::cli {
namespace {

struct Args {
    std::string scene, dir, measure = "contact", inaccuracy = "error";
    std::vector<std::string> methods;
    studies::advise::AdviseOptions opt;
    double poisson = 0;
    bool poisson_given = false;
    bool no_check = false;
    unsigned threads = 0;
};

void run(Args a) {
    if (!a.dir.empty()) check_output_folder(a.dir, "-o");
    a.opt.measure = studies::advise::parse_measure(a.measure, "--measure");
    a.opt.methods = a.methods;
    if (a.poisson_given) a.opt.poisson_ratio = a.poisson;
    a.opt.check_scene = !a.no_check;
    a.opt.check_inaccuracy =
        a.inaccuracy == "warn" ? reference::Inaccuracy::warn : reference::Inaccuracy::error;
    a.opt.threads = studies::checked_threads(a.threads, "--threads");
    const Scene scene = read_scene(a.scene);
    const studies::advise::AdviseResult r = studies::advise::run_advise(scene, a.opt);
    fmt::print("{}", studies::advise::text(r));
    if (!a.dir.empty()) {
        const std::string plotted = studies::advise::write(r, a.dir);
        fmt::print("  -> {}/advise.json, advise.csv, advise.txt, advise.png{}\n", a.dir,
                   studies::advise::writes_check_folders(r) ? ", check/reference, check/run" : "");
        if (!plotted.empty()) fmt::print("  plot: {}\n", plotted);
    }
}

} // namespace

void add_advise_command(CLI::App& app) {
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "advise", "The method and step that reach a target error at least cost for this scene's "
                  "contacts (single-contact trade-off at the quantiles of a pilot run), beside "
                  "t_c/50 and LIGGGHTS' Rayleigh and Hertz criteria");
    cmd->add_option("SCENE", args->scene, "scene file (TOML)")->required();
    cmd->add_option("-o,--output", args->dir, "output folder (advise.json, advise.csv, check/)");
    cmd->add_option("--target-error", args->opt.target,
                    "target relative error of a single contact (default 1e-3)");
    cmd->add_option("--measure", args->measure,
                    "contact (the larger of restitution and overlap), restitution or overlap");
    cmd->add_option("--methods", args->methods,
                    "methods, comma-separated (default: every classic scheme the scene's engine "
                    "runs, and table-curve, table-curve-strang for declared pairs)")
        ->delimiter(',');
    cmd->add_option("--pilot-budget", args->opt.pilot_budget,
                    "particle-steps of the pilot run (default 2e7; 0: no pilot, estimates only)");
    cmd->add_option("--max-steps-per-contact", args->opt.max_steps_per_contact,
                    "the ladder's finest step: the hardest collision time over this (default "
                    "4096)");
    cmd->add_option("--rayleigh-fraction", args->opt.rayleigh_fraction,
                    "the Rayleigh rule's dt as a fraction of the Rayleigh time (default 0.1)");
    cmd->add_option("--hertz-fraction", args->opt.hertz_fraction,
                    "the Hertz rule's dt as a fraction of the Hertz time (default 0.1)");
    CLI::Option* poisson =
        cmd->add_option("--poisson-ratio", args->poisson,
                        "Poisson's ratio for the Rayleigh time of a scene without [[material]]");
    cmd->add_flag("--no-check", args->no_check, "skip the check on the scene itself");
    cmd->add_option("--inaccuracy", args->inaccuracy,
                    "the scene check's reference, where the solver cannot deliver it to its "
                    "stated accuracy (the many-body dashpot's smoothing): error (the check is "
                    "skipped, saying why) or warn (the check runs; the warning is printed and "
                    "in advise.json check_reference_warnings)")
        ->check(CLI::IsMember({"error", "warn"}))
        ->capture_default_str();
    cmd->add_option("--threads", args->threads, "threads (0: all cores)");
    cmd->callback([args, poisson] {
        args->poisson_given = poisson->count() > 0;
        run(*args);
    });
}

} // namespace demlab::cli
