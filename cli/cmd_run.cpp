// `demlab run SCENE --method M --dt DT [-o DIR] [--reference DIR] ...`
// The scene with a fixed-step scheme (dem::run): trajectory.csv, events.csv
// and summary.json (design.md contract) in DIR; with --reference DIR (a
// reference output folder) also the errors against it in "error".
//
// Target restitutions: the damping a reference folder was solved with is
// used when --reference gives one (both runs then see the same law);
// otherwise the reference solver calibrates it here (cli/ may call it, dem/
// never does).
#include "cli/budget_flags.hpp"
#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "cli/run_many.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/scene.hpp"
#include "common/score.hpp"
#include "common/vtk.hpp"
#include "dem/engine.hpp"
#include "dem/read_result.hpp"
#include "dem/schemes.hpp"
#include "reference/solver.hpp"
#include "reference/table_cache.hpp"
#include "studies/tables_for.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace demlab::cli {
namespace {

struct Args {
    std::string scene, method, dir, reference, startup = "rk4", restart = "never", gear = "auto";
    std::vector<std::string> tables; // --table: files instead of the cache
    std::string table_cache;         // --table-cache: the cache folder ("" : build/tables)
    double dt = 0, sample = 0;
    double newton_tol = dem::Options{}.newton_tol;
    int newton_max_iter = dem::Options{}.newton_max_iter;
    bool sample_given = false;
    BudgetFlags budget;
    // many bodies (cli/run_many.hpp)
    int threads = 1;
    double skin = 0;
    bool vtk = false;
    std::string trajectory = "auto";
    double checkpoint_every = 0;
    std::string resume; // --resume DIR
    long sort_every = ManyArgs{}.sort_every;
};

// A declared-pairs scene's samples as VTK frames (the many-body run writes
// its own while it runs).
void write_vtk(const std::string& dir, const Scene& scene, const Result& r) {
    VtkSeries vtk(dir);
    const Trajectory& tr = r.trajectory;
    std::vector<double> radius;
    for (const Body& b : scene.bodies)
        radius.push_back(b.radius);
    const std::size_t n = tr.bodies();
    for (std::size_t s = 0; s < tr.samples(); ++s)
        vtk.write({tr.t[s], std::span<const Vec3>(tr.x).subspan(s * n, n),
                   std::span<const Vec3>(tr.v).subspan(s * n, n), radius});
}

void check_sample(const Args& a) {
    if (!(std::isfinite(a.sample) && (a.sample > 0 || (a.sample == 0 && !a.sample_given))))
        throw InputError(fmt::format("--sample: expected an interval > 0 s (leave it out for the "
                                     "scene's), got {}",
                                     a.sample));
}

dem::Options options(const Args& a, const Scene& scene) {
    if (!dem::find_scheme(a.method))
        throw InputError(fmt::format("--method: unknown method \"{}\" (valid: {})", a.method,
                                     dem::scheme_names()));
    if (!(std::isfinite(a.dt) && a.dt > 0))
        throw InputError(fmt::format("--dt: expected a time step > 0 s, got {}", a.dt));
    if (a.dt > scene.end_time)
        throw InputError(fmt::format("--dt: {} s exceeds the scene's end_time {} s ({})", a.dt,
                                     scene.end_time, scene.source));
    check_sample(a);
    if (a.sample > scene.end_time)
        throw InputError(fmt::format("--sample: {} s exceeds the scene's end_time {} s", a.sample,
                                     scene.end_time));
    if (!(a.newton_tol > 0 && a.newton_tol < 1))
        throw InputError(
            fmt::format("--newton-tol: expected a number in (0, 1), got {}", a.newton_tol));
    const dem::SchemeInfo* info = dem::find_scheme(a.method);
    if (!a.tables.empty() && info->family != "table")
        throw InputError(
            fmt::format("--table: only for --method table or table-curve, not \"{}\"", a.method));
    if (a.newton_max_iter < 1)
        throw InputError(
            fmt::format("--newton-max-iter: expected at least 1, got {}", a.newton_max_iter));
    dem::Options o;
    o.max_steps = a.budget.steps();
    o.max_memory = a.budget.memory_bytes();
    o.progress = true;
    o.method = a.method;
    o.dt = a.dt;
    o.sample_dt = a.sample;
    o.newton_tol = a.newton_tol;
    o.newton_max_iter = a.newton_max_iter;
    o.table_cache = a.table_cache;
    o.startup = a.startup == "low-order" ? dem::Startup::low_order : dem::Startup::rk4;
    o.restart = a.restart == "contact-change" ? dem::Restart::contact_change : dem::Restart::never;
    o.gear_variant = a.gear == "position"   ? dem::GearVariant::position
                     : a.gear == "velocity" ? dem::GearVariant::velocity
                                            : dem::GearVariant::automatic;
    return o;
}

std::string damping_name(const Contact& c) {
    for (const ParamSpec& p : law_info(c.law).params)
        if (p.damping) return std::string(p.name);
    return "damping";
}

// Resolves target restitutions: from the reference folder's "calibration"
// when it has the pair, else by calibrating with the reference solver.
Scene calibrated(const Scene& scene, const nlohmann::json* ref_summary, nlohmann::json& record) {
    record = nlohmann::json::array();
    bool targets = false;
    for (const auto& c : scene.contacts)
        targets = targets || c.target_restitution.has_value();
    if (!targets) return scene;
    Scene s = scene;
    bool missing = false;
    for (std::size_t i = 0; i < s.contacts.size(); ++i) {
        Contact& c = s.contacts[i];
        if (!c.target_restitution) continue;
        const std::string a = s.bodies[static_cast<std::size_t>(c.a)].id, b = s.id_b(c);
        bool found = false;
        if (ref_summary && ref_summary->contains("calibration"))
            for (const auto& cal : (*ref_summary)["calibration"]) {
                const auto pair = cal.value("pair", std::vector<std::string>{});
                if (pair.size() == 2 &&
                    ((pair[0] == a && pair[1] == b) || (pair[0] == b && pair[1] == a))) {
                    const double value = cal.at("value").get<double>();
                    reference::apply_calibration(s, static_cast<int>(i), value);
                    record.push_back({{"pair", {a, b}},
                                      {"parameter", damping_name(c)},
                                      {"value", value},
                                      {"target_restitution", *c.target_restitution},
                                      {"source", "the reference folder's calibration"}});
                    found = true;
                }
            }
        missing = missing || !found;
    }
    if (!missing) return s;
    std::vector<reference::Calibration> cals;
    Scene out = reference::calibrate(scene, reference::Options{}, &cals);
    record = nlohmann::json::array();
    for (const auto& cal : cals) {
        const Contact& c = out.contacts.at(static_cast<std::size_t>(cal.contact));
        record.push_back({{"pair", {out.bodies[static_cast<std::size_t>(c.a)].id, out.id_b(c)}},
                          {"parameter", damping_name(c)},
                          {"value", cal.damping},
                          {"target_restitution", cal.target_restitution},
                          {"achieved_restitution", cal.achieved_restitution},
                          {"impact_speed", cal.impact_speed},
                          {"source", "calibrated by the reference solver"}});
    }
    return out;
}

// `demlab run --resume DIR`: the run of DIR/checkpoint.bin continued; its
// command line comes from the checkpoint (only --threads may change, which
// changes no result).
void resume_run(const Args& a, int threads) {
    RunCheckpoint ck = read_run_checkpoint(a.resume);
    if (file_digest(ck.args.scene_path, "the checkpoint's scene") != ck.scene_digest)
        throw InputError(fmt::format("{}: the scene file has changed since {}/checkpoint.bin was "
                                     "written; a run continues only from the scene it started",
                                     ck.args.scene_path, a.resume));
    Scene scene = read_scene(ck.args.scene_path, ck.args.max_memory);
    if (threads > 0) ck.args.threads = threads;
    run_many_scene(ck.args, std::move(scene), &ck);
}

void run(const Args& a) {
    Scene scene0 = read_scene(a.scene, a.budget.memory_bytes());
    if (a.checkpoint_every != 0 && !scene0.detected)
        throw InputError(fmt::format("--checkpoint-every: only many-body scenes ([[fill]]) "
                                     "checkpoint, so far; {} declares its pairs",
                                     a.scene));
    if (scene0.detected) {
        if (!a.tables.empty())
            throw InputError("--table: a many-body scene reads its tables from the cache "
                             "(--table-cache), one per law shape; table files are not taken");
        const dem::Options o = options(a, scene0);
        if (a.checkpoint_every > 0 && studies::is_table_method(a.method))
            throw InputError(fmt::format("--checkpoint-every: a many-body run of --method {} "
                                         "does not checkpoint, so far",
                                         a.method));
        const dem::SchemeEntry* entry = dem::find_entry(a.method);
        if (a.checkpoint_every > 0 && scene0.frictional() && entry &&
            !std::holds_alternative<const dem::KickDriftKick*>(entry->coefficients))
            throw InputError(fmt::format("--checkpoint-every: a frictional many-body run of "
                                         "--method {} does not checkpoint, so far (its springs' "
                                         "history lives in the scheme; verlet and se do)",
                                         a.method));
        if (o.restart != dem::Restart::never)
            throw InputError(fmt::format(
                "--restart {}: a many-body scene ([[fill]]) has contacts starting and ending at "
                "almost every step, so restarting the history at each would leave the start-up "
                "scheme running; use --restart never",
                a.restart));
        if (!(std::isfinite(a.checkpoint_every) && a.checkpoint_every >= 0) ||
            (a.checkpoint_every > 0 && a.checkpoint_every < a.dt))
            throw InputError(fmt::format("--checkpoint-every: expected an interval of simulated "
                                         "time of at least --dt ({:g} s), got {}",
                                         a.dt, a.checkpoint_every));
        run_many_scene({a.method, a.dir, a.dt, a.sample, a.skin, a.threads, a.vtk, a.trajectory,
                        a.budget.steps(), a.budget.memory_bytes(), o, a.checkpoint_every,
                        std::filesystem::absolute(a.scene).string(), a.sort_every, a.reference},
                       std::move(scene0));
        return;
    }
    if (a.threads != 1)
        throw InputError(fmt::format("--threads {}: only a many-body scene ([[fill]]) runs on "
                                     "several threads; {} declares its pairs",
                                     a.threads, a.scene));
    const dem::Options opt = options(a, scene0);
    nlohmann::json ref_summary;
    Result reference;
    if (!a.reference.empty()) {
        ref_summary = dem::read_summary(a.reference);
        reference = dem::read_result(a.reference, scene0);
    }
    nlohmann::json calibration;
    const Scene scene =
        calibrated(scene0, a.reference.empty() ? nullptr : &ref_summary, calibration);
    const std::string dir = a.dir.empty() ? "out/" + scene.name + "-run-" + a.method : a.dir;
    check_output_folder(dir, "-o");

    // The table methods read pre-integrated tables: found in (or built into)
    // the cache folder before the run; their cost is reported apart.
    dem::Options run_opt = opt;
    nlohmann::json tables_json;
    if (studies::is_table_method(a.method)) {
        reference::TablePlan plan;
        if (!opt.table_cache.empty()) plan.cache_dir = opt.table_cache;
        plan.files = a.tables;
        auto ts = studies::tables_for(scene, a.method, opt.dt, plan);
        tables_json = {
            {"build_s", ts->build_seconds},
            {"load_s", ts->load_seconds},
            {"cache", plan.cache_dir.empty() ? reference::default_cache_dir() : plan.cache_dir}};
        if (!plan.files.empty()) tables_json["files"] = plan.files;
        run_opt.tables = std::move(ts);
    }
    const Result r = dem::run(scene, run_opt);
    const dem::SchemeInfo& s = *dem::find_scheme(a.method);
    nlohmann::json summary = summary_json(scene, r);
    summary["command"] = "run";
    summary["scheme"] = {{"method", a.method},
                         {"description", s.description},
                         {"family", s.family},
                         {"order", s.order},
                         {"steps", s.steps},
                         {"implicit", s.implicit},
                         {"dt", opt.dt},
                         {"sample_interval", opt.sample_dt > 0 ? opt.sample_dt : scene.sample_dt},
                         {"startup", a.startup},
                         {"startup_steps", s.startup_steps},
                         {"restart", a.restart},
                         {"gear_variant", a.gear}};
    if (s.implicit)
        summary["scheme"]["newton"] = {{"tol", opt.newton_tol}, {"max_iter", opt.newton_max_iter}};
    summary["calibration"] = calibration;
    if (!tables_json.is_null()) summary["tables"] = tables_json;
    std::string err_line;
    if (!a.reference.empty()) {
        const Errors e = score(r, reference);
        summary["error"] = errors_json(e);
        summary["reference"] = a.reference;
        err_line = fmt::format("; error vs reference: max position {:.3g} m, max overlap {:.3g} "
                               "(relative), {} of {} episodes matched",
                               e.max_position, e.max_overlap_rel, e.episodes_matched,
                               e.episodes_reference);
    }
    write_result(dir, scene, r, summary, a.trajectory != "none");
    if (a.vtk) write_vtk(dir, scene, r);
    fmt::print("{} with {} (dt = {:g} s): {} contact episodes, {} steps, {} force evaluations, "
               "{:.3g} s{} -> {}\n",
               scene.name, a.method, opt.dt, r.episodes.size(), r.cost.steps, r.cost.force_evals,
               r.cost.wall_s, err_line, dir);
}

} // namespace

void add_run_command(CLI::App& app) {
    auto args = std::make_shared<Args>();
    CLI::App* cmd = app.add_subcommand(
        "run", "Run a scene with a fixed-step scheme; with --reference, score it against a "
               "reference output folder");
    CLI::Option* scene = cmd->add_option("SCENE", args->scene, "scene file (TOML)");
    CLI::Option* method =
        cmd->add_option("--method", args->method, "scheme: " + dem::scheme_names());
    CLI::Option* dt = cmd->add_option("--dt", args->dt, "time step, s");
    cmd->add_option("-o,--output", args->dir, "output folder (default: out/<scene>-run-<method>)");
    cmd->add_option("--reference", args->reference,
                    "reference output folder (demlab reference): adds \"error\" to summary.json");
    cmd->add_option("--table", args->tables,
                    "table methods: table files to use instead of the cache (demlab table "
                    "build), one per contact in scene order or one for all; each is checked "
                    "against its contact");
    cmd->add_option("--table-cache", args->table_cache,
                    "table methods: the folder of built tables, found there or built into it "
                    "(default build/tables)");
    CLI::Option* sample = cmd->add_option("--sample", args->sample,
                                          "output sample interval, s (default: the scene's)");
    add_budget_flags(cmd, args->budget, true);
    cmd->add_option("--startup", args->startup,
                    "multistep start-up: rk4 (RK4 steps) or low-order (the family's lower orders)")
        ->check(CLI::IsMember({"rk4", "low-order"}))
        ->capture_default_str();
    cmd->add_option("--restart", args->restart,
                    "restart the scheme's history: never, or contact-change (after every contact "
                    "onset or separation)")
        ->check(CLI::IsMember({"never", "contact-change"}))
        ->capture_default_str();
    cmd->add_option("--gear-variant", args->gear,
                    "Gear corrector: auto (velocity when a law is damped), position, velocity")
        ->check(CLI::IsMember({"auto", "position", "velocity"}))
        ->capture_default_str();
    cmd->add_option("--newton-tol", args->newton_tol,
                    "implicit schemes: Newton tolerance, relative to the state's scale")
        ->capture_default_str();
    cmd->add_option("--newton-max-iter", args->newton_max_iter,
                    "implicit schemes: Newton iteration cap")
        ->capture_default_str();
    cmd->add_option("--threads", args->threads,
                    "many-body scenes: threads of the force loop and the update (the result is "
                    "the same bit for bit whatever the number)")
        ->check(in_range(1, 1024))
        ->capture_default_str();
    cmd->add_option("--skin", args->skin,
                    "many-body scenes: Verlet list skin, m (default 0.2 x the smallest radius)")
        ->check(in_range(0, 1e300));
    cmd->add_flag("--vtk", args->vtk,
                  "also write particles.pvd and particles/<sample>.vtp (VTK XML for ParaView)");
    cmd->add_option("--trajectory", args->trajectory,
                    "trajectory.csv: auto (up to 64 bodies), csv (always), none")
        ->check(CLI::IsMember({"auto", "csv", "none"}))
        ->capture_default_str();
    cmd->add_option("--sort-every", args->sort_every,
                    "many-body scenes: sort the bodies in memory along the Morton curve again at "
                    "the first list rebuild this many steps after the last (0: never, the "
                    "default; as LIGGGHTS's atom_modify sort)")
        ->check(CLI::Range(0L, 1000000000L))
        ->capture_default_str();
    cmd->add_option("--checkpoint-every", args->checkpoint_every,
                    "many-body scenes: write DIR/checkpoint.bin every this much simulated time, "
                    "s (the folder is then written in place)");
    CLI::Option* resume = cmd->add_option(
        "--resume", args->resume,
        "continue the run whose output folder DIR holds a checkpoint.bin, bit for bit as if it "
        "had never stopped (its settings come from the checkpoint; --threads may change)");
    cmd->callback([cmd, args, sample, scene, method, dt, resume] {
        args->sample_given = sample->count() > 0;
        if (resume->count() > 0) {
            for (const CLI::Option* o : cmd->get_options()) {
                const std::string name = o->get_name();
                if (o->count() == 0 || o == resume || name == "--threads" || name == "--help")
                    continue;
                throw InputError(fmt::format("{}: not with --resume (the run continues with the "
                                             "settings in its checkpoint; only --threads may "
                                             "change)",
                                             o == scene ? "SCENE" : name));
            }
            const CLI::Option* threads = cmd->get_option("--threads");
            resume_run(*args, threads->count() > 0 ? args->threads : 0);
            return;
        }
        for (const CLI::Option* o : {scene, method, dt})
            if (o->count() == 0)
                throw InputError(fmt::format("{} is required (or --resume DIR)",
                                             o == scene ? "SCENE" : o->get_name()));
        run(*args);
    });
}

} // namespace demlab::cli
