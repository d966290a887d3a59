// The many-body reference written as a folder (many_reference_folder.hpp).
#include "studies/many_reference_folder.hpp"

#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "reference/many_budget.hpp"
#include "studies/many_folder.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

namespace demlab::studies {
namespace {

// min / median / max of the finite values (null when there are none).
nlohmann::json spread(std::vector<double> x) {
    x.erase(std::remove_if(x.begin(), x.end(), [](double v) { return !std::isfinite(v); }),
            x.end());
    if (x.empty()) return {{"min", nullptr}, {"median", nullptr}, {"max", nullptr}};
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    const double med = n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
    return {{"min", x.front()}, {"median", med}, {"max", x.back()}};
}

} // namespace

ManyReferenceRun write_many_reference(const Scene& scene, const reference::ManyOptions& opt0,
                                      const std::string& dir, const std::string& method,
                                      const std::string& trajectory, bool say) {
    const bool small = scene.bodies.size() <= 64;
    const bool want_csv = trajectory == "csv" || (trajectory == "auto" && small);
    reference::ManyOptions opt = opt0;
    opt.keep_trajectory = want_csv;
    opt.keep_episodes = true; // the statistics need them; summary lists them up to 64 bodies
    check_output_folder(dir, "-o");
    StagedFolder stage(dir);
    reference::ManyReport rep;
    Result r = reference::solve_many(scene, opt, &rep);

    const bool gravity = !scene.gravity.isZero(), contacts = !scene.rules.empty();
    const bool rotation = scene.frictional(); // the engine's energy.csv columns (cli/run_many.cpp)
    std::string energy = fmt::format("t,kinetic{}{}{},dissipated{}\n",
                                     rotation ? ",rotational" : "", gravity ? ",gravity" : "",
                                     contacts ? ",elastic" : "", contacts ? ",contacts" : "");
    for (const reference::ManyEnergy& e : rep.energy) {
        auto out = std::back_inserter(energy);
        fmt::format_to(out, "{},{}", e.t, e.kinetic);
        if (rotation) fmt::format_to(out, ",{}", e.rotational);
        if (gravity) fmt::format_to(out, ",{}", e.gravity);
        if (contacts) fmt::format_to(out, ",{}", e.elastic);
        fmt::format_to(out, ",{}", e.dissipated);
        if (contacts) fmt::format_to(out, ",{}", e.contacts);
        energy += '\n';
    }
    std::vector<double> impact, rest, xmax;
    for (const Episode& e : r.episodes) {
        impact.push_back(e.impact_speed);
        xmax.push_back(e.max_overlap);
        if (std::isfinite(e.separation)) rest.push_back(e.restitution);
    }
    nlohmann::json summary = summary_json(scene, r);
    if (!small) summary.erase("contacts");
    summary["command"] = "reference";
    summary["bodies"] = scene.bodies.size();
    const reference::ManyCounts& c = rep.counts;
    summary["solver"] = {
        {"integrator", "SUNDIALS CVODE per cluster, closed-form free flight, event-driven"},
        {"method", method},
        {"rtol", opt.base.rtol},
        {"atol", opt.base.atol},
        {"error_norm", "max"},
        {"skin", c.skin},
        {"max_events", opt.base.max_events},
        {"max_minutes", opt.max_minutes},
        {"split_parts", opt.split},
        {"sample_interval", opt.base.sample_dt > 0 ? opt.base.sample_dt : scene.sample_dt},
        {"diagnostics",
         {{"windows", c.windows},
          {"clusters", c.clusters},
          {"continued_clusters", c.continued},
          {"cluster_bodies", c.cluster_bodies},
          {"largest_cluster", c.largest_cluster},
          {"events", c.events},
          {"restarts", c.restarts},
          {"root_returns", c.root_returns},
          {"zero_root_restarts", c.zero_root_restarts},
          {"guarded_boundaries", c.guarded_boundaries},
          {"guarded_rates", c.guarded_rates},
          {"refined_roots", c.refined_roots},
          {"friction_switches", c.friction_switches},
          {"cluster_steps", c.steps},
          {"body_steps", c.body_steps},
          {"body_windows", c.body_windows},
          {"estimated_minutes", reference::detail::ManyBudget::minutes(c)}}}};
    if (!rep.warnings.empty()) summary["solver"]["diagnostics"]["warnings"] = rep.warnings;
    if (rotation && !rep.energy.empty()) {
        // the energy balance of a frictional run: kinetic + rotational +
        // gravity's potential against its start plus the works of the
        // contact forces integrated with the state (many.hpp, ManyReport)
        const reference::ManyEnergy &a = rep.energy.front(), &b = rep.energy.back();
        auto& d = summary["solver"]["diagnostics"];
        d["work_normal"] = rep.work_normal;
        d["work_tangential"] = rep.work_tangential;
        d["energy_residual"] = b.kinetic + b.rotational + b.gravity - rep.work_normal -
                               rep.work_tangential - (a.kinetic + a.rotational + a.gravity);
    }
    summary["contact_statistics"] = {{"count", rep.episodes},
                                     {"open_at_end", rep.open},
                                     {"impact_speed", spread(impact)},
                                     {"restitution", spread(rest)},
                                     {"max_overlap", spread(xmax)}};
    summary["cost"]["events_per_s"] =
        r.cost.wall_s > 0 ? static_cast<double>(c.events) / r.cost.wall_s : 0.0;
    if (want_csv) write_file_atomic(stage.path("trajectory.csv"), trajectory_csv(r.trajectory));
    if (small) write_file_atomic(stage.path("events.csv"), events_csv(scene, r.events));
    write_file_atomic(stage.path("episodes.csv"), episodes_csv(scene, r.episodes));
    write_file_atomic(stage.path("energy.csv"), energy);
    write_file_atomic(stage.path("summary.json"), summary.dump(2) + "\n");
    stage.commit();
    ManyReferenceRun out;
    for (const reference::ManyEnergy& e : rep.energy)
        out.record.energy.add(e.t, e.kinetic, e.dissipated, e.contacts);
    if (say)
        for (const std::string& w : rep.warnings)
            fmt::print(stderr, "warning: {}\n", w);
    if (say)
        fmt::print(
            "{}: {} bodies, {} completed contact episodes ({} open), {} events, {} windows, "
            "{} cluster integrations (largest {} bodies), {} steps, {:.3g} s (estimated {:.3g} "
            "min) -> {}\n",
            scene.name, scene.bodies.size(), rep.episodes, rep.open, c.events, c.windows,
            c.clusters, c.largest_cluster, r.cost.steps, r.cost.wall_s,
            reference::detail::ManyBudget::minutes(c), dir);
    out.record.result = std::move(r);
    out.report = std::move(rep);
    return out;
}

} // namespace demlab::studies
