// `demlab demo [--scenes DIR] [-o DIR]`: the README's main job. Runs
// zhang_whiten_1 and danby_damped through the trade-off tool and prints
// the cheapest method per target error with the cost ratios.
#include "cli/commands.hpp"
#include "common/errors.hpp"
#include "common/output.hpp"
#include "studies/demo.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <memory>

namespace demlab::cli {

void add_demo_command(CLI::App& app) {
    auto opt = std::make_shared<studies::DemoOptions>();
    CLI::App* cmd = app.add_subcommand(
        "demo", "The headline: zhang_whiten_1 and danby_damped through the reference, the table "
                "methods and the classic schemes; cheapest method per target error");
    cmd->add_option("--scenes", opt->scenes_dir,
                    "folder of the bundled scenes (default: data/scenes, relative to the current "
                    "folder: run from the repository root)")
        ->capture_default_str();
    cmd->add_option("-o,--output", opt->out_dir, "output folder")->capture_default_str();
    cmd->add_option("--max-rungs", opt->max_rungs, "steps t_c/2 ... t_c/2^N at most")
        ->capture_default_str();
    cmd->add_option("--methods", opt->methods,
                    "methods, comma-separated (default: every classic scheme, table-curve, "
                    "table-curve-strang; the motion-table methods build a table per step)")
        ->delimiter(',');
    cmd->callback([opt] {
        if (opt->max_rungs < 1 || opt->max_rungs > 24)
            throw InputError(fmt::format("--max-rungs: expected 1 ... 24, got {}", opt->max_rungs));
        const auto scenes = studies::run_demo(*opt);
        const std::string table = studies::demo_table(scenes, *opt);
        fmt::print("demlab demo: cheapest methods per target error (evals: contact force or "
                   "table evaluations; ratio: to the cheapest at that target)\n{}",
                   table);
        write_file_atomic((std::filesystem::path(opt->out_dir) / "demo.txt").string(), table);
    });
}

} // namespace demlab::cli
