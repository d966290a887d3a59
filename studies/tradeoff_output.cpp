// Writers of the trade-off tool: tradeoff.csv (every point), tradeoff.json
// (fronts, choices per target, failures), the work-precision plots.
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/plot.hpp"
#include "dem/engine.hpp"
#include "studies/csv_columns.hpp"
#include "studies/tradeoff_detail.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

namespace demlab::studies::tradeoff_detail {
namespace {

using nlohmann::json;

// A CSV number: empty for NaN (no NaN in any output).
std::string num(double x) {
    return std::isfinite(x) ? fmt::format("{:.17g}", x) : std::string();
}

std::string quoted(std::string s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"')
            out += "\"\"";
        else if (c == '\n' || c == '\r')
            out += ' ';
        else
            out += c;
    }
    return out + "\"";
}

json jnum(double x) {
    return std::isfinite(x) ? json(x) : json(nullptr);
}

json point_json(const TradeoffPoint& p) {
    return {{"method", p.method},
            {"dt", p.dt},
            {"steps_per_collision", p.steps_per_collision},
            {"error", jnum(p.error)},
            {"cost", p.cost},
            {"force_evals", p.force_evals},
            {"jacobian_evals", p.jacobian_evals},
            {"steps", p.steps},
            {"wall_s", jnum(p.wall_s)}};
}

json front_json(const TradeoffResult& r, const std::vector<std::size_t>& front) {
    json a = json::array();
    for (std::size_t i : front)
        a.push_back(point_json(r.points[i]));
    return a;
}

const char* measure_description(Measure m) {
    switch (m) {
    case Measure::position:
        return "max over samples and bodies of |x - x_ref| / length_scale (the reference's "
               "largest maximum overlap)";
    case Measure::restitution:
        return "max over matched episodes of |e - e_ref| / e_ref";
    case Measure::overlap:
        return "max over matched episodes of |x_max - x_max,ref| / x_max,ref";
    }
    return "";
}

// The cheapest point meeting `target` among the table methods (table) or
// the classic schemes (!table), by evaluations.
std::optional<std::size_t> cheapest_family(const TradeoffResult& r,
                                           const std::vector<ParetoPoint>& pts, bool table,
                                           double target) {
    std::optional<std::size_t> best;
    std::vector<std::string> seen;
    for (const TradeoffPoint& p : r.points) {
        const dem::SchemeInfo* info = dem::find_scheme(p.method);
        if (!info || (info->family == "table") != table) continue;
        if (std::find(seen.begin(), seen.end(), p.method) != seen.end()) continue;
        seen.push_back(p.method);
        const auto i = cheapest_of(pts, p.method, target);
        if (i && (!best || pts[*i].cost < pts[*best].cost)) best = i;
    }
    return best;
}

// Per target: the cheapest table-method point against the cheapest classic
// point, with their cost ratios (classic / table).
json table_vs_classic(const TradeoffResult& r, double target) {
    const auto pts = pareto_points(r.points, false);
    const auto t = cheapest_family(r, pts, true, target);
    const auto c = cheapest_family(r, pts, false, target);
    json j = {{"table", t ? point_json(r.points[*t]) : json(nullptr)},
              {"classic", c ? point_json(r.points[*c]) : json(nullptr)}};
    if (t && c) {
        j["ratio_evals"] = r.points[*c].cost / r.points[*t].cost;
        j["ratio_wall"] = jnum(r.points[*c].wall_s / r.points[*t].wall_s);
    }
    return j;
}

json result_json(const Scene& scene, const TradeoffOptions& opt, const TradeoffResult& r) {
    json targets = json::array();
    for (const Choice& c : r.choices) {
        targets.push_back(
            {{"target", c.target},
             {"best", c.best ? point_json(r.points[*c.best]) : json(nullptr)},
             {"runner_up", c.runner_up ? point_json(r.points[*c.runner_up]) : json(nullptr)},
             {"cost_ratio", jnum(c.cost_ratio)},
             {"table_vs_classic", table_vs_classic(r, c.target)}});
    }
    json methods = json::array();
    for (const MethodSummary& s : r.methods)
        methods.push_back(
            {{"method", s.method},
             {"points", s.points},
             {"ok", s.ok},
             {"first_failure_dt", jnum(s.finest_failure_dt)},
             {"first_failure_status",
              s.finest_failure_status.empty() ? json(nullptr) : json(s.finest_failure_status)},
             {"coarsest_ok_dt", jnum(s.coarsest_ok_dt)}});
    int failed = 0;
    for (const TradeoffPoint& p : r.points)
        failed += p.failed();
    return {
        {"scene", r.scene},
        {"scene_file", r.scene_file},
        {"scene_hash", scene.hash},
        {"measure", to_string(r.measure)},
        {"measure_description", measure_description(r.measure)},
        {"length_scale", r.length_scale},
        {"cost_measure", "force_evals + jacobian_evals (contact force or table evaluations)"},
        {"collision_time_estimate", r.collision_time},
        {"ladder", opt.past_reference
                       ? "dt = collision_time_estimate / 2^k, k = 1, 2, ..., max_rungs "
                         "(--past-reference: not stopped at the reference's cost)"
                       : "dt = collision_time_estimate / 2^k, k = 1, 2, ...; a method stops "
                         "before the step whose cost would exceed the reference's"},
        {"max_rungs", opt.quick ? std::min(opt.max_rungs, 5) : opt.max_rungs},
        {"instability_bound", opt.instability},
        {"timing", fmt::format("wall_s: median of {} repeat(s), every point run alone after the "
                               "parallel accuracy sweep",
                               opt.quick ? 1 : opt.repeats)},
        {"reference",
         {{"rtol", opt.reference.rtol},
          {"atol", opt.reference.atol},
          {"cost", r.reference_cost},
          {"wall_s", r.reference_wall_s},
          {"episodes", r.reference_episodes},
          {"cached", r.reference_cached}}},
        {"points", r.points.size()},
        {"failed_points", failed},
        {"front", front_json(r, r.front)},
        {"front_wall", front_json(r, r.front_wall)},
        {"targets", targets},
        {"equal_accuracy", equal_accuracy_json(r.equal)},
        {"methods", methods},
        {"plot", "tradeoff.png"},
        {"plot_message", r.plot_message},
    };
}

plot::Figure work_precision(const TradeoffResult& r, bool wall) {
    plot::Figure f;
    f.title = fmt::format("{}: work-precision ({} error)", r.scene, to_string(r.measure));
    f.xlabel = wall ? "wall time per run, s (median)" : "cost: contact force/table evaluations";
    f.ylabel = fmt::format("relative {} error", to_string(r.measure));
    f.logx = f.logy = true;
    std::map<std::string, plot::Series> per;
    std::vector<std::string> order;
    for (const TradeoffPoint& p : r.points) {
        const double c = wall ? p.wall_s : p.cost;
        if (p.failed() || !(p.error > 0) || !(c > 0)) continue;
        if (!per.count(p.method)) order.push_back(p.method);
        plot::Series& s = per[p.method];
        s.name = p.method;
        s.x.push_back(c);
        s.y.push_back(p.error);
    }
    for (const std::string& m : order)
        f.series.push_back(per[m]);
    plot::Series front{"Pareto front", {}, {}, "lines", true};
    for (std::size_t i : wall ? r.front_wall : r.front) {
        const TradeoffPoint& p = r.points[i];
        if (!(p.error > 0)) continue;
        front.x.push_back(wall ? p.wall_s : p.cost);
        front.y.push_back(p.error);
    }
    if (!front.x.empty()) f.series.push_back(front);
    return f;
}

} // namespace

std::string points_csv(const TradeoffResult& r) {
    using P = TradeoffPoint;
    const std::string measure = to_string(r.measure);
    const CsvColumns<P> cols = {
        {"method", [](const P& p) { return p.method; }},
        {"dt", [](const P& p) { return num(p.dt); }},
        {"steps_per_collision", [](const P& p) { return num(p.steps_per_collision); }},
        {"status", [](const P& p) { return status_name(p.outcome); }},
        {"measure", [&](const P&) { return measure; }},
        {"error", [](const P& p) { return num(p.error); }},
        {"max_position", [](const P& p) { return num(p.errors.max_position); }},
        {"rms_position", [](const P& p) { return num(p.errors.rms_position); }},
        {"final_position", [](const P& p) { return num(p.errors.final_position); }},
        {"max_overlap_rel", [](const P& p) { return num(p.errors.max_overlap_rel); }},
        {"restitution_rel", [](const P& p) { return num(p.errors.restitution_rel); }},
        {"duration_rel", [](const P& p) { return num(p.errors.duration_rel); }},
        {"episodes_run", [](const P& p) { return int_field(p.errors.episodes_run); }},
        {"episodes_reference", [](const P& p) { return int_field(p.errors.episodes_reference); }},
        {"steps", [](const P& p) { return int_field(p.steps); }},
        {"force_evals", [](const P& p) { return int_field(p.force_evals); }},
        {"jacobian_evals", [](const P& p) { return int_field(p.jacobian_evals); }},
        {"cost", [](const P& p) { return num(p.cost); }},
        {"wall_s", [](const P& p) { return num(p.wall_s); }},
        {"on_front", [](const P& p) { return int_field(p.on_front ? 1 : 0); }},
        {"message", [](const P& p) { return quoted(p.outcome.message); }},
    };
    std::string s = csv_header(cols);
    for (const TradeoffPoint& p : r.points)
        s += csv_row(cols, p);
    return s;
}

void write_outputs(const Scene& scene, const TradeoffOptions& opt, TradeoffResult& r) {
    namespace fs = std::filesystem;
    const fs::path dir(opt.out_dir);
    const FolderLock lock(opt.out_dir, "-o", "tradeoff.json"); // one run's files at a time
    write_file_atomic((dir / "tradeoff.csv").string(), points_csv(r));
    if (opt.plot) {
        plot::Rendered a = plot::render(work_precision(r, false), (dir / "tradeoff.png").string());
        plot::Rendered b =
            plot::render(work_precision(r, true), (dir / "tradeoff-wall.png").string());
        r.plot_message = a.message + (b.message.empty() ? "" : "; " + b.message);
    } else {
        r.plot_message = "plots not requested";
    }
    write_file_atomic((dir / "tradeoff.json").string(), result_json(scene, opt, r).dump(2) + "\n");
}

} // namespace demlab::studies::tradeoff_detail
