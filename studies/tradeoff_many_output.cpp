// The many-body trade-off's files (tradeoff_many_detail.hpp): tradeoff.csv,
// tradeoff.json and tradeoff.png (error against wall time per method, the
// reference's wall time as a vertical line).
#include "common/output.hpp"
#include "common/plot.hpp"
#include "studies/tradeoff_many_detail.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>

namespace demlab::studies::tradeoff_many_detail {
namespace {

std::string num(double x) {
    return std::isfinite(x) ? fmt::format("{}", x) : std::string();
}

std::string csv_text(const std::string& s) {
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string points_csv(const ManyTradeoffResult& r) {
    std::string s = "method,dt,steps_per_collision,status,measure,error,position_at_t,"
                    "max_position,time_to_overlap_scale,growth_rate,energy,episode_restitution,"
                    "episode_overlap,restitution_quantiles,max_overlap_quantiles,coordination,"
                    "tangential_velocity,spin,normal_velocity,episodes_matched,unmatched_run,"
                    "unmatched_reference,steps,force_evals,wall_s,"
                    "events,on_front,message\n";
    auto out = std::back_inserter(s);
    for (const ManyTradeoffPoint& p : r.points) {
        const ManyErrors& e = p.errors;
        const bool ok = p.outcome.ok() || std::isfinite(e.summary.max_position);
        auto m = [&](ManyMeasure k) { return ok ? num(many_measure_of(e, k, r.at)) : ""; };
        // --measure tangential: the rebound's parts against the frictional reference
        const bool tg = r.measure == ManyMeasure::tangential && p.outcome.ok();
        const TangentialErrors& te = p.tangential;
        fmt::format_to(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},,{},{}\n",
            p.method, p.dt, p.steps_per_collision, status_name(p.outcome), to_string(r.measure),
            num(p.error), m(ManyMeasure::position_at_t), num(e.summary.max_position),
            num(e.time_to_overlap_scale), num(e.growth_rate), m(ManyMeasure::energy),
            m(ManyMeasure::episode_restitution), m(ManyMeasure::episode_overlap),
            m(ManyMeasure::restitution), m(ManyMeasure::max_overlap), m(ManyMeasure::coordination),
            tg ? num(te.velocity) : "", tg ? num(te.spin) : "", tg ? num(te.normal) : "",
            e.match.pairs.size(), e.match.unmatched_run, e.match.unmatched_reference, p.steps,
            p.force_evals, num(p.wall_s), p.on_front ? 1 : 0, csv_text(p.outcome.message));
    }
    // the reference as a point: no error against itself, its cost
    fmt::format_to(out, "reference,,,ok,{},,,,,,,,,,,,,,,,,,{},,{},{},0,\"{}\"\n",
                   to_string(r.measure), r.reference_steps, r.reference_wall_s, r.reference_events,
                   r.measure == ManyMeasure::tangential ? "event-driven frictional impact, CVODE"
                                                        : "event-driven, CVODE per cluster");
    return s;
}

nlohmann::json point_json(const ManyTradeoffResult& r, std::size_t i) {
    const ManyTradeoffPoint& p = r.points[i];
    nlohmann::json j = {{"method", p.method},
                        {"dt", p.dt},
                        {"steps_per_collision", p.steps_per_collision},
                        {"error", json_number(p.error)},
                        {"wall_s", json_number(p.wall_s)},
                        {"force_evals", p.force_evals}};
    if (r.measure == ManyMeasure::tangential && p.outcome.ok())
        j["tangential"] = {{"velocity", p.tangential.velocity},
                           {"spin", p.tangential.spin},
                           {"normal_velocity", p.tangential.normal}};
    return j;
}

} // namespace

std::string cheaper(const ManyTradeoffResult& r, const Choice& c) {
    return c.best && r.points[*c.best].wall_s < r.reference_wall_s ? "engine" : "reference";
}

void write_outputs(const ManyTradeoffOptions& opt, ManyTradeoffResult& r) {
    namespace fs = std::filesystem;
    const auto path = [&](const char* n) { return (fs::path(opt.out_dir) / n).string(); };
    write_file_atomic(path("tradeoff.csv"), points_csv(r));
    nlohmann::json j;
    j["scene"] = r.scene;
    j["scene_file"] = r.scene_file;
    j["many_body"] = true;
    j["measure"] = to_string(r.measure);
    if (r.measure == ManyMeasure::position_at_t) j["at"] = r.at;
    j["cost_measure"] =
        "wall time, s (the reference's and the engine's evaluations differ in kind)";
    j["collision_time"] = r.collision_time;
    j["collision_time_source"] = r.measure == ManyMeasure::tangential
                                     ? "the frictional reference's contact duration"
                                     : "the reference's median episode duration";
    j["sample_interval"] = r.sample_interval;
    j["reference"] = {{"wall_s", r.reference_wall_s},    {"events", r.reference_events},
                      {"steps", r.reference_steps},      {"episodes", r.reference_episodes},
                      {"cached", r.reference_cached},    {"folder", "reference"},
                      {"warnings", r.reference_warnings}};
    if (r.measure == ManyMeasure::tangential) { // solved in memory: reference/oblique
        j["reference"]["folder"] = nullptr;
        j["reference"]["solver"] = "reference/oblique (one frictional impact)";
    }
    auto& pts = j["points"] = nlohmann::json::array();
    for (std::size_t i = 0; i < r.points.size(); ++i) {
        nlohmann::json pj = point_json(r, i);
        pj["status"] = status_name(r.points[i].outcome);
        if (!r.points[i].outcome.message.empty()) pj["message"] = r.points[i].outcome.message;
        pts.push_back(std::move(pj));
    }
    j["front"] = nlohmann::json::array();
    for (std::size_t i : r.front)
        j["front"].push_back(point_json(r, i));
    auto& tg = j["targets"] = nlohmann::json::array();
    for (const Choice& c : r.choices) {
        nlohmann::json t = {{"target", c.target},
                            {"best", c.best ? point_json(r, *c.best) : nlohmann::json()},
                            {"reference_wall_s", r.reference_wall_s},
                            {"cheaper", cheaper(r, c)}};
        if (c.best)
            t["wall_ratio_reference_to_best"] = r.reference_wall_s / r.points[*c.best].wall_s;
        tg.push_back(std::move(t));
    }
    j["equal_accuracy"] = equal_accuracy_json(r.equal);

    plot::Figure f;
    f.title = fmt::format("{}: {} error against wall time", r.scene, to_string(r.measure));
    f.xlabel = "wall time (s)";
    f.ylabel = fmt::format("{} error (relative)", to_string(r.measure));
    f.logx = f.logy = true;
    std::vector<std::string> methods;
    for (const ManyTradeoffPoint& p : r.points)
        if (std::find(methods.begin(), methods.end(), p.method) == methods.end())
            methods.push_back(p.method);
    double lo = 1e300, hi = 0;
    for (const std::string& m : methods) {
        plot::Series s;
        s.name = m;
        for (const ManyTradeoffPoint& p : r.points)
            if (p.method == m && p.outcome.ok() && p.error > 0) {
                s.x.push_back(p.wall_s), s.y.push_back(p.error);
                lo = std::min(lo, p.error), hi = std::max(hi, p.error);
            }
        f.series.push_back(std::move(s));
    }
    plot::Series ref;
    ref.name = "reference (wall time)";
    ref.style = "lines";
    ref.highlight = true;
    if (hi > 0) ref.x = {r.reference_wall_s, r.reference_wall_s}, ref.y = {lo, hi};
    f.series.push_back(std::move(ref));
    if (opt.plot) {
        const plot::Rendered pr = plot::render(f, path("tradeoff.png"));
        r.plot_message = pr.message;
    }
    j["plot"] = "tradeoff.png";
    j["plot_message"] = r.plot_message;
    write_file_atomic(path("tradeoff.json"), j.dump(2) + "\n");
}

} // namespace demlab::studies::tradeoff_many_detail
