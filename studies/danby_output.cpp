#include "studies/danby_output.hpp"

#include "common/errors.hpp"
#include "common/output.hpp"
#include "studies/csv_columns.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

namespace demlab::studies::danby {
namespace {

std::string num(double x) {
    return std::isfinite(x) ? fmt::format("{:.17g}", x) : "";
}

std::string csv_field(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    if (s.find_first_of(",\"") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

nlohmann::json jnum(double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json();
}

nlohmann::json case_json(const Case& c) {
    return {{"case", c.collision.kind()},
            {"alpha", c.collision.alpha},
            {"target_restitution", c.collision.target_e},
            {"damping", c.collision.damping},
            {"damping_beta", c.collision.beta},
            {"onset_exponent", c.collision.onset_exponent()},
            {"max_overlap", c.exact.max_overlap},
            {"duration", c.exact.duration},
            {"restitution", c.exact.restitution},
            {"exact_from", c.exact.source}};
}

nlohmann::json fit_json(const OrderFit& f) {
    if (!f.ok) return {{"window", f.label}, {"ok", false}, {"points", f.points}};
    return {{"window", f.label},
            {"ok", true},
            {"order", f.order},
            {"points", f.points},
            {"a_min", f.a_min},
            {"a_max", f.a_max},
            {"r2", f.r2},
            {"max_residual_decades", f.max_residual},
            {"log10_coefficient", f.log10_coefficient}};
}

// Spread of |eps| over the points of one scheme and case (N_FM sweep) or
// over one scheme, case and N_FM (restitution sweep).
nlohmann::json spread_json(const SweepResult& r, bool by_nfm) {
    struct Key {
        std::string method;
        int c;
        double nfm;
        bool operator<(const Key& o) const {
            return std::tie(method, c, nfm) < std::tie(o.method, o.c, o.nfm);
        }
    };
    std::map<Key, std::pair<double, double>> range;
    std::vector<Key> keys;
    for (const Point& p : r.points) {
        if (!p.ok() || !(std::abs(p.epsilon) > 0)) continue;
        Key k{p.method, by_nfm ? p.case_index : 0, by_nfm ? 0.0 : p.nfm};
        auto [it, fresh] = range.try_emplace(k, std::abs(p.epsilon), std::abs(p.epsilon));
        if (fresh) keys.push_back(k);
        it->second.first = std::min(it->second.first, std::abs(p.epsilon));
        it->second.second = std::max(it->second.second, std::abs(p.epsilon));
    }
    nlohmann::json out = nlohmann::json::array();
    for (const Key& k : keys) {
        const auto [lo, hi] = range[k];
        nlohmann::json j = {{"scheme", k.method},
                            {"min_abs_epsilon", lo},
                            {"max_abs_epsilon", hi},
                            {"decades", std::log10(hi / lo)}};
        if (by_nfm)
            j["case"] = r.cases[k.c].collision.kind();
        else
            j["n_fm"] = k.nfm;
        out.push_back(j);
    }
    return out;
}

} // namespace

std::string points_csv(const SweepResult& r) {
    using P = Point;
    auto col = [&](const P& p) -> const Collision& { return r.cases[p.case_index].collision; };
    const std::string sweep = to_string(r.sweep);
    const CsvColumns<P> cols = {
        {"sweep", [&](const P&) { return sweep; }},
        {"scheme", [](const P& p) { return p.method; }},
        {"nominal_order", [](const P& p) { return int_field(p.nominal_order); }},
        {"case", [&](const P& p) { return col(p).kind(); }},
        {"alpha", [&](const P& p) { return num(col(p).alpha); }},
        {"target_restitution", [&](const P& p) { return num(col(p).target_e); }},
        {"damping", [&](const P& p) { return num(col(p).damping); }},
        {"damping_beta", [&](const P& p) { return num(col(p).beta); }},
        {"n_fm", [](const P& p) { return num(p.nfm); }},
        {"a", [](const P& p) { return num(p.a); }},
        {"dt_star", [](const P& p) { return num(1 / p.a); }},
        {"dt", [](const P& p) { return num(p.dt); }},
        {"epsilon", [](const P& p) { return num(p.epsilon); }},
        {"abs_epsilon", [](const P& p) { return num(std::abs(p.epsilon)); }},
        {"restitution", [](const P& p) { return num(p.restitution); }},
        {"restitution_error", [](const P& p) { return num(p.restitution_error); }},
        {"duration_error", [](const P& p) { return num(p.duration_error); }},
        {"steps", [](const P& p) { return int_field(p.cost.steps); }},
        {"force_evals", [](const P& p) { return int_field(p.cost.force_evals); }},
        {"wall_s", [](const P& p) { return num(p.cost.wall_s); }},
        {"status",
         [](const P& p) {
             return csv_field(!p.ok()              ? "failed: " + p.outcome.message
                              : p.unstable.empty() ? std::string("ok")
                                                   : "ok, unstable: " + p.unstable);
         }},
    };
    std::string s = csv_header(cols);
    for (const Point& p : r.points)
        s += csv_row(cols, p);
    return s;
}

nlohmann::json fits_json(const SweepResult& r) {
    nlohmann::json j;
    j["study"] = "danby";
    j["source"] = "Danby, Shrimpton & Palmer (2013), Comput. Chem. Eng. 58, 211-222";
    j["sweep"] = to_string(r.sweep);
    j["epsilon"] = "(x_max,num - x_max,exact) / delta_max; numerical peak from the parabola "
                   "through the three steps nearest it (engine episode)";
    j["resolution"] = "a = t_c / dt = 1 / dt*";
    j["cases"] = nlohmann::json::array();
    for (const Case& c : r.cases)
        j["cases"].push_back(case_json(c));
    j["reference_accuracy"] = jnum(r.reference_accuracy);
    j["fit_window"] = {{"floor_elastic", r.fit_floor_elastic},
                       {"floor_damped", r.fit_floor_damped},
                       {"ceiling", r.fit_ceiling},
                       {"split_a", r.split_a},
                       {"min_points", min_fit_points}};
    j["fits"] = nlohmann::json::array();
    for (const SeriesFit& f : r.fits) {
        const Case& c = r.cases[f.case_index];
        nlohmann::json e = {{"scheme", f.method},
                            {"nominal_order", f.nominal_order},
                            {"case", c.collision.kind()},
                            {"alpha", c.collision.alpha},
                            {"target_restitution", c.collision.target_e},
                            {"n_fm", f.nfm},
                            {"onset_limit", c.collision.onset_exponent() + 1}};
        for (const OrderFit& o : f.fits)
            e["fits"][o.label] = fit_json(o);
        j["fits"].push_back(e);
    }
    if (r.sweep == Sweep::nfm) j["nfm_spread"] = spread_json(r, true);
    if (r.sweep == Sweep::restitution) j["restitution_spread"] = spread_json(r, false);
    int failed = 0;
    for (const Point& p : r.points)
        failed += p.ok() ? 0 : 1;
    j["points"] = r.points.size();
    j["failed_points"] = failed;
    j["wall_s"] = r.wall_s;
    return j;
}

std::string summary_text(const SweepResult& r) {
    std::string s;
    if (!r.fits.empty()) {
        s += fmt::format("{:<7} {:>3} {:<16} {:>5} {:>4}  {:>14} {:>14} {:>14}\n", "scheme", "ord",
                         "case", "N_FM", "q+1", "order (all)", "low-a", "high-a");
        for (const SeriesFit& f : r.fits) {
            const Case& c = r.cases[f.case_index];
            std::string label =
                c.collision.damped()
                    ? fmt::format("damped e={} b={}", c.collision.target_e, c.collision.beta)
                    : fmt::format("elastic a={}", c.collision.alpha);
            s += fmt::format("{:<7} {:>3} {:<16} {:>5} {:>4}", f.method, f.nominal_order, label,
                             f.nfm, c.collision.onset_exponent() + 1);
            for (const OrderFit& o : f.fits)
                s += o.ok ? fmt::format("  {:>5.2f} [{:.0f}-{:.0f}]", o.order, o.a_min, o.a_max)
                          : fmt::format("  {:>14}", "-");
            s += "\n";
        }
    } else {
        const nlohmann::json j = fits_json(r);
        const char* key = r.sweep == Sweep::nfm ? "nfm_spread" : "restitution_spread";
        for (const auto& e : j[key])
            s += fmt::format("{:<7} {:<8} |eps| {:.3g} .. {:.3g} ({:.2f} decades)\n",
                             e["scheme"].get<std::string>(),
                             e.contains("case") ? e["case"].get<std::string>()
                                                : fmt::format("N_FM={}", e["n_fm"].get<double>()),
                             e["min_abs_epsilon"].get<double>(), e["max_abs_epsilon"].get<double>(),
                             e["decades"].get<double>());
    }
    int failed = 0;
    for (const Point& p : r.points)
        failed += p.ok() ? 0 : 1;
    s += fmt::format("{} points ({} failed) in {:.1f} s\n", r.points.size(), failed, r.wall_s);
    return s;
}

} // namespace demlab::studies::danby
