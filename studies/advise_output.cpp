// What `demlab advise` prints and writes (studies/advise.hpp): the table on
// stdout (also advise.txt), advise.csv (every single-contact point),
// advise.json (the population, the per-method steps, the advice, the usual
// rules, the scene-level checks) and, where the scene was checked, the
// check's reference and run as contract folders in check/.
#include "common/law_registry.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "studies/advise.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace demlab::studies::advise {
namespace {

using nlohmann::json;

std::string law_text(const Law& law) {
    std::string s(law_name(law));
    for (const auto& [name, value] : law_params(law))
        s += fmt::format(" {}={:.6g}", name, value);
    return s;
}

std::string g(double x, const char* unit = "") {
    return std::isfinite(x) ? fmt::format("{:.4g}{}", x, unit) : std::string("-");
}

std::string quoted(std::string s) {
    std::string out = "\"";
    for (char c : s)
        out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return out + "\"";
}

std::string csv_num(double x) {
    return std::isfinite(x) ? fmt::format("{:.17g}", x) : std::string();
}

std::string quantile_text(const AdviseResult& r, std::size_t q) {
    const Quantile& Q = r.population.quantiles[q];
    const ContactType& t = r.population.types[Q.type];
    return fmt::format("{} / {} / {} {:.4g} m/s", t.name, t.pairs[Q.pair].label, Q.label, Q.speed);
}

json quantile_json(const AdviseResult& r, std::size_t q) {
    const Quantile& Q = r.population.quantiles[q];
    const ContactType& t = r.population.types[Q.type];
    return {{"type", t.name},
            {"pair", t.pairs[Q.pair].label},
            {"quantile", Q.label},
            {"impact_speed", Q.speed},
            {"m_eff", t.pairs[Q.pair].m_eff},
            {"r_eff", t.pairs[Q.pair].r_eff},
            {"collision_time", json_number(Q.collision_time)},
            {"left_out", r.left_out[q]}};
}

json check_json(const SceneCheck& c) {
    return {{"status", c.status},
            {"method", c.method},
            {"dt", json_number(c.dt)},
            {"error", json_number(c.error)},
            {"position_error", json_number(c.position_error)},
            {"episodes", c.episodes},
            {"episodes_reference", c.episodes_reference},
            {"run_evals", json_number(c.run_evals)},
            {"reference_evals", json_number(c.reference_evals)},
            {"message", c.message}};
}

json result_json(const AdviseResult& r) {
    const Population& pop = r.population;
    json types = json::array();
    for (const ContactType& t : pop.types) {
        json pairs = json::array();
        for (const MassPair& p : t.pairs)
            pairs.push_back({{"label", p.label},
                             {"m_a", json_number(p.m_a)},
                             {"r_a", p.r_a},
                             {"m_b", json_number(p.m_b)},
                             {"r_b", p.r_b},
                             {"m_eff", p.m_eff},
                             {"r_eff", p.r_eff}});
        types.push_back(
            {{"name", t.name},
             {"law", law_text(t.law)},
             {"wall", t.wall},
             {"gravity_normal", t.gravity_normal},
             {"pairs", pairs},
             {"pilot_episodes", t.speeds.size()},
             {"pilot_speed_min", json_number(t.speeds.empty() ? nan : t.speeds.front())},
             {"pilot_speed_max", json_number(t.speeds.empty() ? nan : t.speeds.back())},
             {"speed_estimate", t.speed_estimate},
             {"estimate_how", t.estimate_how},
             {"note", t.note}});
    }
    json quantiles = json::array();
    for (std::size_t q = 0; q < pop.quantiles.size(); ++q)
        quantiles.push_back(quantile_json(r, q));
    json methods = json::array();
    for (const MethodAdvice& m : r.methods)
        methods.push_back({{"method", m.method},
                           {"dt", json_number(m.dt)},
                           {"worst_error", json_number(m.worst_error)},
                           {"hardest", m.hardest},
                           {"evals_per_step", json_number(m.evals_per_step)},
                           {"cost_rate", json_number(m.cost_rate)},
                           {"best_error", json_number(m.best_error)},
                           {"best_error_dt", json_number(m.best_error_dt)},
                           {"refused", m.refused}});
    json rules = json::array();
    const MethodAdvice& b = r.methods[*r.best];
    for (const Rule& rule : r.rules) {
        json errs = json::array();
        for (double e : rule.errors)
            errs.push_back(json_number(e));
        rules.push_back({{"name", rule.name},
                         {"method", "verlet"},
                         {"definition", rule.definition},
                         {"time", json_number(rule.time)},
                         {"fraction", json_number(rule.fraction)},
                         {"dt", json_number(rule.dt)},
                         {"dt_over_advice", json_number(rule.dt / b.dt)},
                         {"advice_fraction_of_time", json_number(b.dt / rule.time)},
                         {"errors", errs},
                         {"worst_error", json_number(rule.worst_error)},
                         {"meets_target", rule.worst_error <= r.options.target},
                         {"failure", rule.failure},
                         {"not_applicable", rule.not_applicable}});
    }
    json checks = json::array();
    for (const SceneCheck& c : r.checks)
        checks.push_back(check_json(c));
    const Pilot& p = pop.pilot;
    return {{"scene", r.scene},
            {"scene_file", r.scene_file},
            {"scene_hash", r.scene_hash},
            {"target_error", r.options.target},
            {"measure", to_string(r.options.measure)},
            {"measure_description",
             "relative error of one contact against the reference solver: restitution |e - "
             "e_ref|/e_ref, overlap |x_max - x_max,ref|/x_max,ref, contact the larger of the two"},
            {"cost_measure", "evaluations (force + Jacobian) per step / dt: per contact and "
                             "simulated second"},
            {"pilot",
             {{"ran", p.ran},
              {"method", p.method},
              {"dt", p.dt},
              {"end_time", p.end_time},
              {"steps", p.steps},
              {"episodes", p.episodes},
              {"wall_s", p.wall_s},
              {"budget", p.budget}}},
            {"types", types},
            {"quantiles", quantiles},
            {"hardest_collision_time", r.hardest_collision_time},
            {"tc95", json_number(r.tc95)},
            {"methods", methods},
            {"advice",
             {{"method", b.method},
              {"dt", b.dt},
              {"worst_error", b.worst_error},
              {"hardest", b.hardest},
              {"cost_rate", b.cost_rate},
              {"steps_per_collision_tc95", json_number(r.tc95 / b.dt)}}},
            {"scene_advice", r.refined.tried ? json{{"method", r.refined.method},
                                                    {"dt", json_number(r.refined.dt)},
                                                    {"cost_rate", json_number(r.refined.cost_rate)},
                                                    {"scene_runs", r.refined.checks},
                                                    {"check", check_json(r.refined.check)}}
                                             : json(nullptr)},
            {"rules", rules},
            {"checks", checks},
            {"check_reference_warnings", r.reference.warnings}};
}

std::string points_csv(const AdviseResult& r) {
    std::string s = "method,dt,type,pair,quantile,impact_speed,status,error,restitution_rel,"
                    "overlap_rel,evals_per_step,message\n";
    for (const Point& p : r.points) {
        const Quantile& q = r.population.quantiles[p.quantile];
        const ContactType& t = r.population.types[q.type];
        s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", p.method, csv_num(p.dt),
                         quoted(t.name), quoted(t.pairs[q.pair].label), q.label, csv_num(q.speed),
                         status_name(p.outcome), csv_num(p.error), csv_num(p.restitution_rel),
                         csv_num(p.overlap_rel), csv_num(p.evals_per_step),
                         quoted(p.outcome.message));
    }
    return s;
}

} // namespace

std::string text(const AdviseResult& r) {
    const Population& pop = r.population;
    const MethodAdvice& b = r.methods[*r.best];
    std::string s = fmt::format("{} ({}): target {:g}, {} error of a single contact\n", r.scene,
                                r.scene_file, r.options.target, to_string(r.options.measure));
    const Pilot& p = pop.pilot;
    s += p.ran ? fmt::format("pilot: {} at dt {:.4g} s, {} ({} impacts, {:.3g} s)\n", p.method,
                             p.dt, p.budget, p.episodes, p.wall_s)
               : fmt::format("pilot: none ({})\n", p.budget);
    for (const ContactType& t : pop.types) {
        s += fmt::format("  {}: {}{}; {} pilot impacts", t.name, law_text(t.law),
                         t.wall ? ", wall" : "", t.speeds.size());
        if (!t.speeds.empty())
            s += fmt::format(" at {:.4g} ... {:.4g} m/s", t.speeds.front(), t.speeds.back());
        s += fmt::format("; estimate {:.4g} m/s{}\n", t.speed_estimate,
                         t.note.empty() ? "" : "; " + t.note);
    }
    s += "quantiles (single contacts against the reference):\n";
    for (std::size_t q = 0; q < pop.quantiles.size(); ++q) {
        const MassPair& mp = pop.types[pop.quantiles[q].type].pairs[pop.quantiles[q].pair];
        s += fmt::format("  {:>2}  {}: m_eff {:.4g} kg, r_eff {:.4g} m, t_c {:.4g} s{}\n", q,
                         quantile_text(r, q), mp.m_eff, mp.r_eff, pop.quantiles[q].collision_time,
                         r.left_out[q].empty() ? "" : "; left out: " + r.left_out[q]);
    }
    s += fmt::format("methods: the coarsest step meeting {:g} on every quantile\n"
                     "  {:<18} {:>11} {:>9} {:>11} {:>12} {:>8}  {}\n",
                     r.options.target, "method", "dt s", "t_c95/dt", "worst err", "evals/s",
                     "x best", "hardest quantile");
    for (const MethodAdvice& m : r.methods) {
        if (std::isfinite(m.dt))
            s += fmt::format("  {:<18} {:>11.4g} {:>9.4g} {:>11.3g} {:>12.4g} {:>8.3g}  {}\n",
                             m.method, m.dt, r.tc95 / m.dt, m.worst_error, m.cost_rate,
                             m.cost_rate / b.cost_rate, m.hardest);
        else if (!m.refused.empty())
            s += fmt::format("  {:<18} refused: {}\n", m.method, m.refused);
        else
            s += fmt::format("  {:<18} never (best {} at dt {})\n", m.method, g(m.best_error),
                             g(m.best_error_dt, " s"));
    }
    s += fmt::format("advice: {} at dt = {:.4g} s ({:.4g} steps per t_c95 = {:.4g} s), worst "
                     "error {:.3g} ({}), {:.4g} evaluations per contact per simulated second\n",
                     b.method, b.dt, r.tc95 / b.dt, r.tc95, b.worst_error, b.hardest, b.cost_rate);
    s += "usual rules (velocity Verlet):\n";
    for (const Rule& rule : r.rules) {
        if (!rule.not_applicable.empty()) {
            s += fmt::format("  {:<9} n/a: {}\n", rule.name, rule.not_applicable);
            continue;
        }
        s += fmt::format(
            "  {:<9} time {:.4g} s, dt = {:g} x time = {:.4g} s ({:.3g} x the "
            "advice's); worst error {}{}; the advice is {:.3g} of its time\n",
            rule.name, rule.time, rule.fraction, rule.dt, rule.dt / b.dt, g(rule.worst_error),
            rule.worst_error <= r.options.target ? " (meets)" : " (misses)", b.dt / rule.time);
        if (!rule.failure.empty()) s += "            " + rule.failure + "\n";
    }
    for (const std::string& w : r.reference.warnings)
        s += fmt::format("scene check's reference accepted with a warning (--inaccuracy warn): "
                         "{}\n",
                         w);
    for (const SceneCheck& c : r.checks) {
        s += fmt::format("scene check {} dt {:.4g} s: {}", c.method, c.dt, c.status);
        if (std::isfinite(c.error))
            s += fmt::format(", error {:.3g} over {} episodes, position {:.3g} of the largest "
                             "overlap; {:.4g} evaluations (reference {:.4g}{})",
                             c.error, c.episodes, c.position_error, c.run_evals, c.reference_evals,
                             c.reference_evals < c.run_evals ? ": the reference is cheaper" : "");
        s += c.message.empty() ? "\n" : ": " + c.message + "\n";
    }
    const Refined& f = r.refined;
    if (f.tried && f.check.status == "ok")
        s += fmt::format("advice checked on the scene: {} at dt = {:.4g} s meets it there (error "
                         "{:.3g}; {:.3g} x the single-contact advice's cost; {:.4g} evaluations, "
                         "reference {:.4g}{}; {} scene runs)\n",
                         f.method, f.dt, f.check.error, f.cost_rate / b.cost_rate,
                         f.check.run_evals, f.check.reference_evals,
                         f.check.reference_evals < f.check.run_evals ? ": the reference is cheaper"
                                                                     : "",
                         f.checks);
    else if (f.tried)
        s += fmt::format("advice checked on the scene: {}\n", f.check.message);
    return s;
}

bool writes_check_folders(const AdviseResult& r) {
    const bool advised_ran =
        !r.checks.empty() &&
        (r.checks.front().status == "ok" || (r.refined.tried && r.refined.check.status == "ok"));
    return r.reference.available && advised_ran && !r.population.scene.detected;
}

std::string write(const AdviseResult& r, const std::string& dir) {
    namespace fs = std::filesystem;
    const fs::path d(dir);
    const FolderLock lock(dir, "-o", "advise.json"); // written last: the folder's marker
    if (writes_check_folders(r)) {
        const Scene& scene = r.population.scene;
        fs::create_directories(d / "check");
        write_result((d / "check" / "reference").string(), scene, r.reference.result,
                     summary_json(scene, r.reference.result));
        nlohmann::json summary = summary_json(scene, r.advised_run);
        summary["error"] = errors_json(score(r.advised_run, r.reference.result));
        write_result((d / "check" / "run").string(), scene, r.advised_run, summary);
    }
    write_file_atomic((d / "advise.csv").string(), points_csv(r));
    write_file_atomic((d / "advise.txt").string(), text(r));
    const std::string message = plot(r, (d / "advise.png").string());
    write_file_atomic((d / "advise.json").string(), result_json(r).dump(2) + "\n");
    return message;
}

} // namespace demlab::studies::advise
