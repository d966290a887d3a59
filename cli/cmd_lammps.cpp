// `demlab export lammps SCENE --dt DT` (a scene as a LAMMPS input for
// demlab-lammps) and `demlab import lammps DUMP --scene SCENE --dt DT` (a
// LAMMPS dump back as a demlab result folder, scored against a reference
// with --reference). docs/lammps.md.
#include "cli/commands.hpp"
#include "cli/export_lammps.hpp"
#include "cli/lammps_dump.hpp"
#include "common/errors.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/score.hpp"
#include "dem/granular_setup.hpp"
#include "dem/granular_table.hpp"
#include "dem/read_result.hpp"
#include "reference/many.hpp"
#include "reference/solver.hpp"
#include "reference/table_cache.hpp"
#include "studies/tables_for.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace demlab::cli {
namespace {

struct ExportArgs {
    std::string scene, dir, method = "verlet", table_cache;
    double dt = 0, skin = 0;
};

struct ImportArgs {
    std::string dump, scene, dir, reference;
    double dt = 0;
};

void check_dt(double dt) {
    if (!(dt > 0 && std::isfinite(dt)))
        throw InputError(fmt::format("--dt: expected a time step > 0 (s), got {}", dt));
}

void run_export(const ExportArgs& a) {
    check_dt(a.dt);
    if (!(a.skin >= 0 && std::isfinite(a.skin)))
        throw InputError(fmt::format("--skin: expected a length >= 0 (m), got {}", a.skin));
    if (a.method != "verlet" && a.method != "table")
        throw InputError(fmt::format("--method: expected verlet (fix nve/demlab) or table (fix "
                                     "table/demlab with the tables), got '{}'",
                                     a.method));
    const Scene scene0 = read_scene(a.scene);
    // Declared contacts with a target restitution: calibrated here as `demlab
    // run` calibrates them, so that both runs use the same damping value;
    // rules are calibrated by pair_style demlab itself (the same calibration).
    Scene scene = scene0.detected ? scene0 : reference::calibrate(scene0, reference::Options{});
    std::optional<LammpsTables> tables;
    if (a.method == "table" && scene.detected) {
        // The tables `demlab run --method table --dt DT` reads (built into
        // the cache if missing), from the rules calibrated as the run
        // calibrates them; pair_style demlab calibrates the same value and
        // checks it against the table's.
        scene = reference::calibrate_rules(std::move(scene), reference::Options{});
        reference::TablePlan plan;
        if (!a.table_cache.empty()) plan.cache_dir = a.table_cache;
        const auto ts = studies::many_tables_for(scene, "table", a.dt, plan);
        const dem::ManyTablePlan groups = dem::many_table_plan(scene, "table");
        const dem::RuleTables rt = dem::rule_tables(scene);
        tables.emplace();
        tables->rule_file.assign(scene.rules.size(), "");
        const auto place = [&](const std::vector<int>& rules, const std::vector<int>& group) {
            for (std::size_t k = 0; k < rules.size(); ++k)
                if (group[k] >= 0)
                    tables->rule_file[static_cast<std::size_t>(rules[k])] =
                        std::filesystem::absolute(
                            ts->sources.at(static_cast<std::size_t>(group[k])))
                            .lexically_normal()
                            .string();
        };
        place(rt.body_rules, groups.body_group);
        place(rt.wall_rules, groups.wall_group);
    } else if (a.method == "table") {
        // Declared contacts: one table per contact, as `demlab run --method
        // table` prepares them (reference::prepare_tables).
        reference::TablePlan plan;
        if (!a.table_cache.empty()) plan.cache_dir = a.table_cache;
        const auto ts = studies::tables_for(scene, "table", a.dt, plan);
        tables.emplace();
        for (const std::string& f : ts->sources)
            tables->contact_file.push_back(
                std::filesystem::absolute(f).lexically_normal().string());
    }
    const LammpsInput in = lammps_input(scene, a.dt, a.skin, tables ? &*tables : nullptr);
    const std::string dir = a.dir.empty() ? "out/" + scene.name + "-lammps" : a.dir;
    create_folder(dir, "-o");
    const std::filesystem::path p(dir);
    write_file_atomic((p / "data.lammps").string(), in.data);
    write_file_atomic((p / "in.lammps").string(), in.input);
    fmt::print("{}: {} bodies, {} steps of {:g} s, a sample every {} steps -> {}/in.lammps "
               "(run there: demlab-lammps -in in.lammps)\n",
               scene.name, scene.bodies.size(), in.steps, a.dt, in.dump_every, dir);
}

void run_import(const ImportArgs& a) {
    check_dt(a.dt);
    const Scene scene = read_scene(a.scene);
    Result r;
    r.trajectory = read_lammps_dump(a.dump, scene, a.dt);
    const std::string dir = a.dir.empty() ? "out/" + scene.name + "-lammps-import" : a.dir;
    check_output_folder(dir, "-o");
    nlohmann::json summary = summary_json(scene, r);
    summary["command"] = "import lammps";
    summary["dump"] = a.dump;
    summary["dt"] = a.dt;
    std::string err_line;
    if (!a.reference.empty()) {
        const Result reference = dem::read_result(a.reference, scene);
        const Errors e = score(r, reference);
        summary["error"] = errors_json(e);
        summary["reference"] = a.reference;
        err_line = fmt::format("; error vs reference: max position {:.3g} m, final {:.3g} m",
                               e.max_position, e.final_position);
    }
    write_result(dir, scene, r, summary);
    fmt::print("{}: {} samples of {} bodies from {}{} -> {}\n", scene.name, r.trajectory.samples(),
               r.trajectory.bodies(), a.dump, err_line, dir);
}

} // namespace

void add_lammps_commands(CLI::App& app) {
    CLI::App* ex = app.add_subcommand("export", "write a scene for another code");
    ex->require_subcommand(1);
    auto ea = std::make_shared<ExportArgs>();
    CLI::App* e = ex->add_subcommand(
        "lammps", "write a LAMMPS input and data file of a scene for demlab-lammps "
                  "(pair_style demlab, fix nve/demlab: demlab's verlet; --method table: the "
                  "table method)");
    e->add_option("SCENE", ea->scene, "scene file (TOML)")->required();
    e->add_option("--dt", ea->dt, "time step, s")->required();
    e->add_option("-o,--output", ea->dir, "output folder (default: out/<scene>-lammps)");
    e->add_option("--skin", ea->skin, "neighbour skin, m (default: 0.1 of the largest radius)");
    e->add_option("--method", ea->method,
                  "verlet (fix nve/demlab, default) or table (many-body scenes: the tables of "
                  "`demlab run --method table`, fix table/demlab)");
    e->add_option("--table-cache", ea->table_cache,
                  "--method table: table cache folder (default build/tables)");
    e->callback([ea] { run_export(*ea); });

    CLI::App* im = app.add_subcommand("import", "read another code's output as a demlab result");
    im->require_subcommand(1);
    auto ia = std::make_shared<ImportArgs>();
    CLI::App* i = im->add_subcommand(
        "lammps", "read a LAMMPS dump (id x y z vx vy vz) of an exported scene as a result "
                  "folder (trajectory.csv, summary.json); with --reference, score it");
    i->add_option("DUMP", ia->dump, "LAMMPS dump file (dump custom)")->required();
    i->add_option("--scene", ia->scene, "the scene it was exported from")->required();
    i->add_option("--dt", ia->dt, "the time step of the LAMMPS run, s")->required();
    i->add_option("-o,--output", ia->dir, "output folder (default: out/<scene>-lammps-import)");
    i->add_option("--reference", ia->reference,
                  "reference output folder (demlab reference): adds \"error\" to summary.json");
    i->callback([ia] { run_import(*ia); });
}

} // namespace demlab::cli
