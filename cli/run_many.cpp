// `demlab run` on a many-body scene ([[fill]] blocks, contacts by
// detection): dem::run_many, with the outputs that scale (design.md, "Many
// bodies"): summary.json with "bodies", the cost's throughput keys and
// "contact_statistics"; energy.csv; trajectory.csv up to 64 bodies or with
// --trajectory csv; --vtk frames. Everything is written into a staged folder
// that replaces DIR only once the run has finished, except with checkpoints
// (--checkpoint-every, --resume): then DIR is written in place under a lock,
// checkpoint.bin replaced atomically, summary.json last and checkpoint.bin
// removed once the run is complete.
#include "cli/run_many.hpp"

#include "cli/run_many_score.hpp"

#include "common/checkpoint.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/result_json.hpp"
#include "common/vtk.hpp"
#include "dem/granular.hpp"
#include "reference/many.hpp"
#include "reference/solver.hpp"
#include "studies/many_folder.hpp"
#include "studies/tables_for.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <memory>
#include <optional>
#include <utility>

namespace demlab::cli {
namespace {

nlohmann::json spread_json(const dem::Spread& s) {
    return {{"min", json_number(s.min)},
            {"median", json_number(s.median)},
            {"max", json_number(s.max)}};
}

// A rule's target restitution, calibrated once on a unit pair
// (reference::calibrate_rules), with what was calibrated for summary.json.
Scene calibrated_rules(Scene scene, nlohmann::json& record) {
    record = nlohmann::json::array();
    std::vector<reference::RuleCalibration> cals;
    Scene s = reference::calibrate_rules(std::move(scene), reference::Options{}, &cals);
    for (const auto& [rule, c] : cals)
        record.push_back({{"rule", rule},
                          {"value", c.damping},
                          {"target_restitution", c.target_restitution},
                          {"achieved_restitution", c.achieved_restitution},
                          {"impact_speed", c.impact_speed},
                          {"source", "calibrated by the reference solver on one pair"}});
    return s;
}

// Episode events (onset, maximum overlap, separation) in time order.
std::vector<Event> events_of(const std::vector<Episode>& eps) {
    std::vector<Event> ev;
    for (const Episode& e : eps) {
        ev.push_back({e.onset, EventKind::onset, e.pair});
        ev.push_back({e.t_max_overlap, EventKind::max_overlap, e.pair});
        if (std::isfinite(e.separation))
            ev.push_back({e.separation, EventKind::separation, e.pair});
    }
    std::stable_sort(ev.begin(), ev.end(),
                     [](const Event& a, const Event& b) { return a.t < b.t; });
    return ev;
}

} // namespace

void run_many_scene(const ManyArgs& a, Scene scene0, const RunCheckpoint* resume) {
    const bool small = scene0.bodies.size() <= 64;
    const bool want_csv = a.trajectory == "csv" || (a.trajectory == "auto" && small);
    const bool scoring = !a.reference.empty();
    if (scoring && (a.checkpoint_every > 0 || resume))
        throw InputError("--reference: not with --checkpoint-every or --resume; score a run that "
                         "is not checkpointed");
    // read before the run: a wrong folder fails in a second, not after the run
    std::optional<studies::ManyFolder> ref;
    if (scoring) ref = read_many_reference(a.reference, scene0, a.dt, a.sample);
    dem::ManyOptions opt;
    opt.method = a.method;
    opt.dt = a.dt;
    opt.sample_dt = a.sample;
    opt.threads = a.threads;
    opt.skin = a.skin;
    opt.max_steps = a.max_steps;
    opt.max_memory = a.max_memory;
    opt.keep_trajectory = want_csv || scoring;
    opt.keep_episodes = small || scoring;
    opt.progress = true;
    opt.startup = a.scheme.startup;
    opt.newton_tol = a.scheme.newton_tol;
    opt.newton_max_iter = a.scheme.newton_max_iter;
    opt.gear_variant = a.scheme.gear_variant;
    opt.reorder_every = a.sort_every;
    if (const std::string why = dem::many_body_refusal(a.method); !why.empty())
        throw InputError(why);
    if (const std::string why = dem::friction_refusal(scene0, a.method); !why.empty())
        throw InputError(why);
    nlohmann::json calibration;
    // the scene moves into its calibrated copy: one list of bodies, not two
    Scene scene = calibrated_rules(std::move(scene0), calibration);
    const std::size_t nbodies = scene.bodies.size();
    const std::string dir = a.dir.empty() ? "out/" + scene.name + "-run-" + a.method : a.dir;
    check_output_folder(dir, "-o");
    // The table methods: one table per law shape, from (or built into) the cache.
    nlohmann::json tables_json;
    if (studies::is_table_method(a.method)) {
        reference::TablePlan plan;
        if (!a.scheme.table_cache.empty()) plan.cache_dir = a.scheme.table_cache;
        opt.tables = studies::many_tables_for(scene, a.method, a.dt, plan);
        tables_json = {{"count", opt.tables->sources.size()},
                       {"files", opt.tables->sources},
                       {"build_s", opt.tables->build_seconds},
                       {"load_s", opt.tables->load_seconds}};
    }

    // A checkpointed run writes in place (its checkpoints and frames must
    // outlive the process), locked, summary.json last; any other is staged.
    const bool in_place = a.checkpoint_every > 0 || resume;
    std::optional<StagedFolder> stage;
    std::optional<FolderLock> lock;
    if (in_place) {
        lock.emplace(dir, "-o", "summary.json");
        if (resume)
            remove_temporaries(dir); // a killed run's half-written file
        else
            clear_result_folder(dir);
    } else {
        stage.emplace(dir);
    }
    const auto path = [&](const std::string& name) {
        return in_place ? dir + "/" + name : stage->path(name);
    };
    std::unique_ptr<VtkSeries> vtk;
    if (a.vtk) vtk = std::make_unique<VtkSeries>(in_place ? dir : stage->path(""));
    if (vtk && resume) vtk->resume(resume->vtk_times);
    const bool gravity = !scene.gravity.isZero(), contacts = !scene.rules.empty();
    const bool rotation = scene.frictional();
    // shortest round-trip decimals ({} of fmt), as trajectory.csv writes them
    std::string energy = resume
                             ? resume->energy
                             : fmt::format("t,kinetic{}{}{},dissipated{}\n",
                                           rotation ? ",rotational" : "", gravity ? ",gravity" : "",
                                           contacts ? ",elastic" : "", contacts ? ",contacts" : "");
    ManySeries series; // energy.csv's figures, for the score
    std::vector<Vec3> xs, vs, ws;
    std::vector<double> rs;
    const auto sink = [&](const dem::ManySample& s) {
        const auto& e = s.energy;
        auto out = std::back_inserter(energy);
        fmt::format_to(out, "{},{}", s.t, e.kinetic);
        if (rotation) fmt::format_to(out, ",{}", e.rotational);
        if (gravity) fmt::format_to(out, ",{}", e.gravity);
        if (contacts) fmt::format_to(out, ",{}", e.elastic);
        fmt::format_to(out, ",{}", e.dissipated);
        if (contacts) fmt::format_to(out, ",{}", e.contacts);
        energy += '\n';
        if (scoring) series.add(s.t, e.kinetic, e.dissipated, e.contacts);
        if (!vtk) return;
        const std::size_t n = s.id.size();
        xs.resize(n), vs.resize(n), rs.resize(n), ws.resize(s.wx.empty() ? 0 : n);
        for (std::size_t k = 0; k < n; ++k) { // scene order
            const auto i = static_cast<std::size_t>(s.id[k]);
            xs[i] = Vec3(s.x[k], s.y[k], s.z[k]);
            vs[i] = Vec3(s.vx[k], s.vy[k], s.vz[k]);
            rs[i] = s.radius[k];
            if (!ws.empty()) ws[i] = Vec3(s.wx[k], s.wy[k], s.wz[k]);
        }
        vtk->write({s.t, xs, vs, rs, ws});
    };
    if (a.checkpoint_every > 0) {
        const std::uint64_t digest = file_digest(a.scene_path, "the scene");
        opt.checkpoint_steps =
            std::max<long>(1, static_cast<long>(std::llround(a.checkpoint_every / a.dt)));
        opt.checkpoint = [&, digest](long, const std::string& state) {
            const RunCheckpoint ck{a, digest, energy, vtk ? vtk->times() : std::vector<double>{},
                                   state};
            write_checkpoint(path("checkpoint.bin"), encode_checkpoint(ck));
        };
    }
    if (resume) {
        opt.resume = &resume->engine;
        opt.resume_source = path("checkpoint.bin");
    }
    // above 64 bodies and unscored nothing after the run needs the body list:
    // the engine frees it once it has its own arrays
    dem::ManyResult m = small || scoring ? dem::run_many(scene, opt, sink)
                                         : dem::run_many(std::move(scene), opt, sink);
    Result& r = m.result;
    r.events = events_of(r.episodes);

    nlohmann::json summary = summary_json(scene, r);
    if (!small) summary.erase("contacts");
    summary["command"] = "run";
    summary["bodies"] = nbodies;
    const dem::SchemeInfo& info = *dem::find_scheme(a.method);
    summary["scheme"] = {{"method", a.method},
                         {"description", info.description},
                         {"family", info.family},
                         {"order", info.order},
                         {"implicit", info.implicit},
                         {"dt", a.dt},
                         {"sample_interval", a.sample > 0 ? a.sample : scene.sample_dt},
                         {"samples_at", "the step nearest each sample time"}};
    if (info.startup_steps > 0)
        summary["scheme"]["startup"] = a.scheme.startup == dem::Startup::rk4 ? "rk4" : "low-order";
    if (info.implicit)
        summary["scheme"]["newton"] = {{"tol", opt.newton_tol},
                                       {"max_iter", opt.newton_max_iter},
                                       {"linear_solver", "BiCGSTAB, diagonal preconditioner, "
                                                         "sparse Jacobian"}};
    summary["calibration"] = calibration;
    auto& cost = summary["cost"];
    cost["particle_steps_per_s"] = m.particle_steps_per_s;
    cost["neighbour_rebuilds"] = m.rebuilds;
    cost["memory_sorts"] = m.sorts;
    cost["neighbour_s"] = m.neighbour_s;
    cost["threads"] = m.threads;
    cost["bytes_per_body"] =
        nbodies == 0 ? 0.0 : static_cast<double>(m.bytes) / static_cast<double>(nbodies);
    const auto& st = m.statistics;
    summary["contact_statistics"] = {{"count", st.episodes},
                                     {"open_at_end", st.open},
                                     {"impact_speed", spread_json(st.impact_speed)},
                                     {"restitution", spread_json(st.restitution)},
                                     {"max_overlap", spread_json(st.max_overlap)}};
    if (a.checkpoint_every > 0) summary["checkpoint_every"] = a.checkpoint_every;
    if (!tables_json.is_null()) {
        tables_json["off_grid_contact_steps"] = m.table_outside;
        tables_json["curve_contact_steps"] = m.table_curve;
        summary["tables"] = tables_json;
        for (const std::string& w : m.table_warnings)
            fmt::print(stderr, "demlab: warning: {}\n", w);
    }
    std::string score_line;
    if (scoring) {
        ManyRecord rec{std::move(r), std::move(series)}; // moved back below: no copy
        summary["error"] = write_many_score(scene, rec, *ref, stage->path(""), score_line);
        r = std::move(rec.result);
        summary["reference"] = a.reference;
    }
    if (want_csv) write_file_atomic(path("trajectory.csv"), trajectory_csv(r.trajectory));
    if (small) write_file_atomic(path("events.csv"), events_csv(scene, r.events));
    if (opt.keep_episodes)
        write_file_atomic(path("episodes.csv"), studies::episodes_csv(scene, r.episodes));
    write_file_atomic(path("energy.csv"), energy);
    write_file_atomic(path("summary.json"), summary.dump(2) + "\n");
    if (in_place) {
        std::error_code ec;
        std::filesystem::remove(path("checkpoint.bin"), ec); // the run is complete
    } else {
        stage->commit();
    }
    fmt::print("{} with {} (dt = {:g} s): {} bodies, {} steps, {} completed contact episodes, "
               "{:.3g} particle-steps/s on {} thread{}, {} neighbour rebuilds, {:.3g} s{} -> {}\n",
               scene.name, a.method, a.dt, nbodies, r.cost.steps, st.episodes,
               m.particle_steps_per_s, m.threads, m.threads == 1 ? "" : "s", m.rebuilds,
               r.cost.wall_s, score_line, dir);
}

} // namespace demlab::cli
