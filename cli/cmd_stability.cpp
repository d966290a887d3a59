// `demlab stability [-o DIR] [--scenes DIR] [--methods LIST] [--only PARTS]
//                   [--contacts N] [--budget S] [--threads N]`
// The numerical extremes of every scheme and the table method: robustness
// at a = 2, 3, 5, 9, the largest stable step, sweeps against closed forms
// and the reference solver, energy drift over many contacts
// (docs/stability.md).
#include "cli/commands.hpp"
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "studies/stability.hpp"
#include "studies/sweep.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <memory>

namespace demlab::cli {

void add_stability_command(CLI::App& app) {
    auto opt = std::make_shared<studies::stability::Options>();
    auto only = std::make_shared<std::vector<std::string>>();
    CLI::App* cmd = app.add_subcommand(
        "stability", "Numerical extremes: every method at a = 2, 3, 5, 9 steps per collision, "
                     "the largest stable step, mass/speed/stiffness/restitution/alpha sweeps, "
                     "energy drift over 1e6 contacts");
    cmd->add_option("-o,--output", opt->out_dir, "output folder")->capture_default_str();
    cmd->add_option("--scenes", opt->scenes_dir, "folder of the bundled scenes")
        ->capture_default_str();
    cmd->add_option("--methods", opt->methods, "methods, comma-separated (default: all)")
        ->delimiter(',');
    cmd->add_option("--only", *only,
                    "parts to run, comma-separated: robustness,limits,sweeps,drift")
        ->delimiter(',')
        ->check(CLI::IsMember({"robustness", "limits", "sweeps", "drift"}));
    cmd->add_option("--contacts", opt->drift_contacts, "contacts of the energy-drift runs")
        ->capture_default_str();
    cmd->add_option("--budget", opt->drift_budget_s,
                    "seconds per method for the drift run (fewer contacts when a pilot says "
                    "longer)")
        ->capture_default_str();
    cmd->add_option("--threads", opt->threads, "threads (0: all cores)");
    cmd->callback([opt, only] {
        opt->threads = studies::checked_threads(opt->threads, "--threads");
        if (opt->drift_contacts < 1)
            throw InputError(fmt::format("--contacts: expected >= 1, got {}", opt->drift_contacts));
        if (!(opt->drift_budget_s > 0))
            throw InputError(fmt::format("--budget: expected > 0, got {}", opt->drift_budget_s));
        for (const auto& m : opt->methods)
            if (!dem::find_scheme(m))
                throw InputError(fmt::format("--methods: unknown method '{}' (expected one of {})",
                                             m, dem::scheme_names()));
        if (!only->empty()) {
            auto has = [&](const char* p) {
                return std::find(only->begin(), only->end(), p) != only->end();
            };
            opt->run_robustness = has("robustness");
            opt->run_limits = has("limits");
            opt->run_sweeps = has("sweeps");
            opt->run_drift = has("drift");
        }
        const auto study = studies::stability::run(*opt);
        fmt::print("{}", studies::stability::text(study, *opt));
        studies::stability::write(study, *opt);
        fmt::print("-> {}/stability.csv, stability_limits.csv, stability_drift.csv, "
                   "stability.json\n",
                   opt->out_dir);
    });
}

} // namespace demlab::cli
