// Outputs of `demlab study zhang-whiten`: runs.csv (every run), series.csv
// (height and error against time of the plotted runs), zhang-whiten.json
// (every run, the comparisons, the paper's figures beside them) and the
// figures, through the one plotting path (common/plot.hpp).
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/plot.hpp"
#include "studies/csv_columns.hpp"
#include "studies/zhang_whiten.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>

namespace demlab::studies::zw {
namespace {

using json = nlohmann::json;

std::string num(double x) {
    return std::isfinite(x) ? fmt::format("{:.10g}", x) : "";
}

json jnum(double x) {
    return std::isfinite(x) ? json(x) : json();
}

std::string quoted(std::string s) {
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : c == '\n' ? std::string(" ") : std::string(1, c);
    return q + "\"";
}

std::string label(const Run& r) {
    std::string s = fmt::format("{} dt {:g}", r.method, r.dt);
    if (r.table_dt > 0) s += fmt::format(" (table step {:g})", r.table_dt);
    return s;
}

// The paper's reported figures (physics.md; their section 6).
json paper(int n) {
    if (n == 1)
        return {{"envelope_m", 0.02},
                {"table", {{"dt", 0.01}, {"build_s", 3.3}, {"run_s", 5.1}}},
                {"table_runs", json::array({{{"dt", 0.1}, {"build_s", 3.8}, {"run_s", 0.7}},
                                            {{"dt", 0.01}, {"build_s", 3.3}, {"run_s", 5.1}},
                                            {{"dt", 0.001}, {"build_s", 3.5}, {"run_s", 50.6}}})},
                {"force_summation_runs", json::array({{{"dt", 0.01}, {"run_s", 7.7}},
                                                      {{"dt", 0.001}, {"run_s", 65.9}},
                                                      {{"dt", 0.0001}, {"run_s", 651}}})},
                {"claim", "table dt 0.01 and force summation dt 0.0001 of similar accuracy: "
                          "651 s against 5.1 s (128x), 8.4 s with the table build (77x)"}};
    return {{"envelope_m", 0.04},
            {"table", {{"dt", 0.001}, {"build_s", 16.4}, {"run_s", 76.4}}},
            {"force_summation_runs", json::array({{{"dt", 1e-5}, {"run_s", 10394}}})},
            {"claim", "table dt 0.001 and force summation dt 0.00001 of similar accuracy: "
                      "10394 s against 92.8 s with the build (112x)"}};
}

json run_json(const Run& r) {
    return {{"method", r.method},
            {"dt", r.dt},
            {"table_dt", jnum(r.table_dt > 0 ? r.table_dt : nan)},
            {"role", r.role},
            {"status", status_name(r.outcome)},
            {"message", r.outcome.message},
            {"max_error", jnum(r.max_error)},
            {"max_error_before_multiple_contact", jnum(r.max_error_before)},
            {"error", errors_json(r.errors)},
            {"steps", r.steps},
            {"force_evals", r.force_evals},
            {"jacobian_evals", r.jacobian_evals},
            {"wall_s", jnum(r.wall_s)},
            {"table_build_s", r.table_build_s},
            {"table_stored_build_s", r.table_stored_build_s},
            {"table_accuracy", jnum(r.table_accuracy)},
            {"warnings", r.warnings}};
}

json comparison_json(const Comparison& c) {
    return {{"against", c.against},
            {"table_method", c.table_method},
            {"table_dt", c.table_dt},
            {"table_error", jnum(c.table_error)},
            {"table_wall_s", jnum(c.table_wall_s)},
            {"table_build_s", c.table_build_s},
            {"table_evals", c.table_evals},
            {"classic_method", c.classic_method},
            {"classic_dt", jnum(c.classic_method.empty() ? nan : c.classic_dt)},
            {"classic_error", jnum(c.classic_error)},
            {"classic_wall_s", jnum(c.classic_wall_s)},
            {"classic_evals", c.classic_evals},
            {"reached", std::isfinite(c.ratio_wall)},
            {"ratio_wall", jnum(c.ratio_wall)},
            {"ratio_wall_with_build", jnum(c.ratio_wall_with_build)},
            {"ratio_evals", jnum(c.ratio_evals)},
            {"interpolated",
             {{"method", c.interp_method},
              {"wall_s", jnum(c.interp_wall_s)},
              {"evals", jnum(c.interp_evals)},
              {"ratio_wall", jnum(c.ratio_wall_interp)},
              {"ratio_evals", jnum(c.ratio_evals_interp)}}}};
}

std::string runs_csv(const StudyResult& r) {
    struct R {
        const Example& ex;
        const Run& u;
    };
    const CsvColumns<R> cols = {
        {"example", [](const R& x) { return int_field(x.ex.number); }},
        {"method", [](const R& x) { return x.u.method; }},
        {"dt", [](const R& x) { return num(x.u.dt); }},
        {"table_dt", [](const R& x) { return x.u.table_dt > 0 ? num(x.u.table_dt) : ""; }},
        {"role", [](const R& x) { return x.u.role; }},
        {"status", [](const R& x) { return status_name(x.u.outcome); }},
        {"max_error", [](const R& x) { return num(x.u.max_error); }},
        {"max_error_before_multiple", [](const R& x) { return num(x.u.max_error_before); }},
        {"rms_position", [](const R& x) { return num(x.u.errors.rms_position); }},
        {"final_position", [](const R& x) { return num(x.u.errors.final_position); }},
        {"max_overlap_rel", [](const R& x) { return num(x.u.errors.max_overlap_rel); }},
        {"restitution_rel", [](const R& x) { return num(x.u.errors.restitution_rel); }},
        {"episodes_run", [](const R& x) { return int_field(x.u.errors.episodes_run); }},
        {"episodes_reference", [](const R& x) { return int_field(x.u.errors.episodes_reference); }},
        {"steps", [](const R& x) { return int_field(x.u.steps); }},
        {"force_evals", [](const R& x) { return int_field(x.u.force_evals); }},
        {"jacobian_evals", [](const R& x) { return int_field(x.u.jacobian_evals); }},
        {"wall_s", [](const R& x) { return num(x.u.wall_s); }},
        {"table_build_s", [](const R& x) { return num(x.u.table_build_s); }},
        {"table_stored_build_s", [](const R& x) { return num(x.u.table_stored_build_s); }},
        {"table_accuracy", [](const R& x) { return num(x.u.table_accuracy); }},
        {"message", [](const R& x) { return quoted(x.u.outcome.message); }},
    };
    std::string s = csv_header(cols);
    for (const Example& ex : r.examples)
        for (const Run& u : ex.runs)
            s += csv_row(cols, R{ex, u});
    return s;
}

std::string series_csv(const StudyResult& r) {
    std::string s = "example,method,dt,table_dt,body,t,y,error\n";
    for (const Example& ex : r.examples) {
        std::vector<std::string> ids;
        for (const Body& b : ex.scene.bodies)
            if (!b.fixed()) ids.push_back(b.id);
        for (const Run& u : ex.runs)
            for (std::size_t b = 0; b < u.y.size() && b < ids.size(); ++b)
                for (std::size_t k = 0; k < u.t.size(); ++k)
                    s += fmt::format("{},{},{},{},{},{},{},{}\n", ex.number, u.method, num(u.dt),
                                     u.table_dt > 0 ? num(u.table_dt) : "", ids[b], num(u.t[k]),
                                     num(u.y[b][k]), num(u.error[b][k]));
    }
    return s;
}

const Run* find(const Example& ex, const std::string& method, double dt, double table_dt = 0) {
    for (const Run& r : ex.runs)
        if (r.method == method && std::abs(r.dt - dt) < 1e-12 * dt &&
            std::abs(r.table_dt - table_dt) < 1e-12 && !r.failed() && !r.t.empty())
            return &r;
    return nullptr;
}

// Height of every moving body against time: reference and the given runs.
plot::Figure displacement(const Example& ex, const std::vector<const Run*>& runs) {
    plot::Figure f;
    f.title = fmt::format("Zhang & Whiten example {}: height of the ball centres", ex.number);
    f.xlabel = "time (s)";
    f.ylabel = "height y (m)";
    const Trajectory& tr = ex.reference.trajectory;
    std::size_t moving = 0;
    for (std::size_t b = 0; b < tr.bodies(); ++b) {
        if (ex.scene.bodies[b].fixed()) continue;
        plot::Series s{fmt::format("{} reference", tr.ids[b]), {}, {}, "lines", true};
        for (std::size_t k = 0; k < tr.samples(); ++k) {
            s.x.push_back(tr.t[k]);
            s.y.push_back(tr.pos(k, b)[1]);
        }
        f.series.push_back(std::move(s));
        for (const Run* r : runs)
            if (r && moving < r->y.size())
                f.series.push_back(
                    {fmt::format("{} {}", tr.ids[b], label(*r)), r->t, r->y[moving], "lines"});
        ++moving;
    }
    return f;
}

// Signed height error against time with the paper's envelope.
plot::Figure error_plot(const Example& ex, const std::vector<const Run*>& runs,
                        const std::string& what) {
    plot::Figure f;
    f.title = fmt::format("Zhang & Whiten example {}: height error, {}", ex.number, what);
    f.xlabel = "time (s)";
    f.ylabel = "y - y_reference (m)";
    std::vector<std::string> ids;
    for (const Body& b : ex.scene.bodies)
        if (!b.fixed()) ids.push_back(b.id);
    for (const Run* r : runs) {
        if (!r) continue;
        for (std::size_t b = 0; b < r->error.size(); ++b)
            f.series.push_back(
                {ids.size() > 1 ? fmt::format("{} {}", ids[b], label(*r)) : label(*r), r->t,
                 r->error[b], "lines"});
    }
    const double end = ex.scene.end_time;
    for (double sign : {1.0, -1.0})
        f.series.push_back({fmt::format("paper's envelope {:+g} m", sign * ex.envelope),
                            {0, end},
                            {sign * ex.envelope, sign * ex.envelope},
                            "lines"});
    if (std::isfinite(ex.t_multiple))
        f.series.push_back({"first multiple contact",
                            {ex.t_multiple, ex.t_multiple},
                            {-2 * ex.envelope, 2 * ex.envelope},
                            "lines"});
    return f;
}

// Error against wall time per method (the ladders): the cost side.
plot::Figure work_precision(const Example& ex) {
    plot::Figure f;
    f.title =
        fmt::format("Zhang & Whiten example {}: max position error against run time", ex.number);
    f.xlabel = "run wall time (s, median of repeats; tables built beforehand)";
    f.ylabel = std::isfinite(ex.t_multiple) ? "max |x - x_ref| before the multiple contact (m)"
                                            : "max |x - x_ref| over the run (m)";
    f.logx = f.logy = true;
    std::map<std::string, plot::Series> by;
    std::vector<std::string> order;
    for (const Run& r : ex.runs) {
        if (r.failed() || r.role == "fig9" || !(r.wall_s > 0)) continue;
        const double e = std::isfinite(ex.t_multiple) ? r.max_error_before : r.max_error;
        if (!(e > 0)) continue;
        auto [it, fresh] = by.try_emplace(r.method);
        if (fresh) {
            order.push_back(r.method);
            it->second.name = r.method;
            it->second.highlight = r.method.rfind("table", 0) == 0;
        }
        it->second.x.push_back(r.wall_s);
        it->second.y.push_back(e);
    }
    for (const std::string& m : order)
        f.series.push_back(by[m]);
    return f;
}

} // namespace

std::string summary_text(const StudyResult& r) {
    std::string s;
    for (const Example& ex : r.examples) {
        const bool multi = std::isfinite(ex.t_multiple);
        s += fmt::format("\nExample {} ({}): reference {} episodes, {:.3g} s", ex.number,
                         ex.scene_file, ex.reference.episodes.size(), ex.reference_wall_s);
        if (multi)
            s += fmt::format("; first multiple contact at t = {:.4g} s, after it a {:g} m change "
                             "of the start moves the reference by up to {:.3g}x that",
                             ex.t_multiple, ex.perturbation, ex.sensitivity);
        s += fmt::format("\n  {:<12} {:>9} {:>11} {:>11} {:>10} {:>10}  (paper's envelope "
                         "+-{:g} m)\n",
                         "method", "dt (s)", "max err (m)", multi ? "before (m)" : "", "evals",
                         "run (s)", ex.envelope);
        for (const Run& u : ex.runs) {
            if (u.role == "ladder") continue;
            if (u.failed()) {
                s += fmt::format("  {:<12} {:>9g}  {}\n", u.method, u.dt, status_name(u.outcome));
                continue;
            }
            s +=
                fmt::format("  {:<12} {:>9g} {:>11.3g} {:>11} {:>10} {:>10.3g}{}\n", u.method, u.dt,
                            u.max_error, multi ? fmt::format("{:.3g}", u.max_error_before) : "",
                            u.force_evals + u.jacobian_evals, u.wall_s,
                            u.table_dt > 0 ? fmt::format("  (table step {:g})", u.table_dt) : "");
        }
        for (const Comparison& c : ex.comparisons) {
            if (!std::isfinite(c.ratio_wall)) {
                s += fmt::format("  {} dt {:g} (error {:.3g} m): no run of {} reached it\n",
                                 c.table_method, c.table_dt, c.table_error, c.against);
                continue;
            }
            s += fmt::format("  {} dt {:g} (error {:.3g} m) against {}: {} dt {:g} (error {:.3g} "
                             "m) costs {:.3g}x the run time ({:.3g}x with the table build), "
                             "{:.3g}x the evaluations\n",
                             c.table_method, c.table_dt, c.table_error, c.against, c.classic_method,
                             c.classic_dt, c.classic_error, c.ratio_wall, c.ratio_wall_with_build,
                             c.ratio_evals);
            if (std::isfinite(c.ratio_wall_interp))
                s += fmt::format("    at exactly its error ({} interpolated): {:.3g}x the run "
                                 "time, {:.3g}x the evaluations\n",
                                 c.interp_method, c.ratio_wall_interp, c.ratio_evals_interp);
        }
    }
    return s;
}

void write_outputs(const Options& opt, StudyResult& r) {
    namespace fs = std::filesystem;
    const FolderLock lock(opt.out_dir, "-o", "zhang-whiten.json"); // one run's files at a time
    const fs::path dir = opt.out_dir;
    write_file_atomic((dir / "runs.csv").string(), runs_csv(r));
    write_file_atomic((dir / "series.csv").string(), series_csv(r));
    if (opt.plot) {
        std::vector<std::pair<plot::Figure, std::string>> figs;
        for (const Example& ex : r.examples) {
            const std::string p = fmt::format("ex{}-", ex.number);
            if (ex.number == 1) {
                figs.push_back({displacement(ex, {find(ex, "table", 0.01), find(ex, "fe", 0.01)}),
                                p + "displacement.png"});
                figs.push_back({error_plot(ex,
                                           {find(ex, "table", 0.1), find(ex, "table", 0.01),
                                            find(ex, "table", 0.001), find(ex, "fe", 1e-4),
                                            find(ex, "table-strang", 0.01)},
                                           "the table method and force summation"),
                                p + "error-table.png"});
                figs.push_back(
                    {error_plot(ex,
                                {find(ex, "fe", 0.01), find(ex, "fe", 0.001), find(ex, "fe", 1e-4)},
                                "force summation"),
                     p + "error-fe.png"});
                figs.push_back(
                    {error_plot(ex, {find(ex, "table", 0.01), find(ex, "table", 0.005, 0.01)},
                                "a run step below the table step"),
                     p + "error-fig9.png"});
            } else {
                figs.push_back(
                    {displacement(ex, {find(ex, "table", 0.001)}), p + "displacement.png"});
                figs.push_back({error_plot(ex,
                                           {find(ex, "table", 0.001), find(ex, "fe", 1e-5),
                                            find(ex, "table-strang", 0.001)},
                                           "the table method and force summation"),
                                p + "error-table.png"});
            }
            if (opt.classic) figs.push_back({work_precision(ex), p + "cost.png"});
        }
        for (auto& [fig, name] : figs) {
            const plot::Rendered rd = plot::render(fig, (dir / name).string());
            if (!rd.drawn) r.plot_message = rd.message;
        }
    }
    json j = {{"study", "zhang-whiten"},
              {"source", "Zhang & Whiten (1998), Powder Technology 98, 223-230, section 6"},
              {"table_accuracy_requested", opt.accuracy},
              {"repeats", opt.repeats},
              {"error_measure", "max over samples and bodies of |x - x_ref| (m); with a "
                                "multiple contact, also before its first time"},
              {"examples", json::array()}};
    for (const Example& ex : r.examples) {
        json e = {{"example", ex.number},
                  {"scene", ex.scene_file},
                  {"reference_wall_s", ex.reference_wall_s},
                  {"reference_rhs_evals", ex.reference.cost.rhs_evals},
                  {"reference_episodes", ex.reference.episodes.size()},
                  {"first_multiple_contact_t", jnum(ex.t_multiple)},
                  {"timing_sensitivity",
                   {{"perturbation_m", ex.perturbation},
                    {"amplification_after_multiple_contact", jnum(ex.sensitivity)}}},
                  {"envelope_m", ex.envelope},
                  {"paper", paper(ex.number)},
                  {"runs", json::array()},
                  {"comparisons", json::array()}};
        for (const Run& u : ex.runs)
            e["runs"].push_back(run_json(u));
        for (const Comparison& c : ex.comparisons)
            e["comparisons"].push_back(comparison_json(c));
        j["examples"].push_back(std::move(e));
    }
    if (!r.plot_message.empty()) j["plot"] = r.plot_message;
    write_file_atomic((dir / "zhang-whiten.json").string(), j.dump(2));
}

} // namespace demlab::studies::zw
