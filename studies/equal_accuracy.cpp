// Costs at equal accuracy (equal_accuracy.hpp).
#include "studies/equal_accuracy.hpp"

#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace demlab::studies {
namespace {

const double qnan = std::numeric_limits<double>::quiet_NaN();

// The cheapest method of one family by one cost (evals or wall).
std::optional<std::size_t> cheapest(const std::vector<MethodAtTarget>& ms, bool table,
                                    EqualAccuracy MethodAtTarget::*cost) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < ms.size(); ++i) {
        if (ms[i].table != table || !std::isfinite((ms[i].*cost).cost)) continue;
        if (!best || (ms[i].*cost).cost < (ms[*best].*cost).cost) best = i;
    }
    return best;
}

double ratio(const EqualAccuracyRow& r, const std::optional<std::size_t>& c,
             const std::optional<std::size_t>& t, EqualAccuracy MethodAtTarget::*cost) {
    if (!c || !t) return qnan;
    return (r.methods[*c].*cost).cost / (r.methods[*t].*cost).cost;
}

nlohmann::json jnum(double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json cost_json(const EqualAccuracy& e) {
    return {{"cost", jnum(e.cost)},
            {"upper_bound", e.bound},
            {"dt_coarse", jnum(e.dt_coarse)},
            {"dt_fine", jnum(e.dt_fine)}};
}

nlohmann::json pick_json(const EqualAccuracyRow& r, const std::optional<std::size_t>& i,
                         EqualAccuracy MethodAtTarget::*cost) {
    if (!i) return nullptr;
    nlohmann::json j = cost_json(r.methods[*i].*cost);
    j["method"] = r.methods[*i].method;
    return j;
}

std::string pick_text(const EqualAccuracyRow& r, const std::optional<std::size_t>& i,
                      EqualAccuracy MethodAtTarget::*cost, const char* unit, double scale) {
    if (!i) return "none";
    const EqualAccuracy& e = r.methods[*i].*cost;
    return fmt::format("{} {}{:.4g} {}", r.methods[*i].method, e.bound ? "<= " : "", e.cost * scale,
                       unit);
}

} // namespace

std::vector<EqualAccuracyRow> equal_accuracy(const std::vector<ParetoPoint>& by_evals,
                                             const std::vector<ParetoPoint>& by_wall,
                                             const std::vector<double>& targets) {
    std::vector<std::string> names;
    for (const ParetoPoint& p : by_evals)
        if (std::find(names.begin(), names.end(), p.method) == names.end())
            names.push_back(p.method);
    std::vector<EqualAccuracyRow> rows;
    for (double t : targets) {
        EqualAccuracyRow r;
        r.target = t;
        for (const std::string& m : names)
            r.methods.push_back(
                {m, is_table_method(m), cost_at(by_evals, m, t), cost_at(by_wall, m, t)});
        r.table_evals = cheapest(r.methods, true, &MethodAtTarget::evals);
        r.table_wall = cheapest(r.methods, true, &MethodAtTarget::wall);
        r.classic_evals = cheapest(r.methods, false, &MethodAtTarget::evals);
        r.classic_wall = cheapest(r.methods, false, &MethodAtTarget::wall);
        r.ratio_evals = ratio(r, r.classic_evals, r.table_evals, &MethodAtTarget::evals);
        r.ratio_wall = ratio(r, r.classic_wall, r.table_wall, &MethodAtTarget::wall);
        rows.push_back(std::move(r));
    }
    return rows;
}

nlohmann::json equal_accuracy_json(const std::vector<EqualAccuracyRow>& rows) {
    nlohmann::json a = nlohmann::json::array();
    for (const EqualAccuracyRow& r : rows) {
        nlohmann::json per = nlohmann::json::array();
        for (const MethodAtTarget& m : r.methods)
            per.push_back({{"method", m.method},
                           {"table", m.table},
                           {"evals", cost_json(m.evals)},
                           {"wall_s", cost_json(m.wall)}});
        a.push_back({{"target", r.target},
                     {"table_by_evals", pick_json(r, r.table_evals, &MethodAtTarget::evals)},
                     {"classic_by_evals", pick_json(r, r.classic_evals, &MethodAtTarget::evals)},
                     {"table_by_wall", pick_json(r, r.table_wall, &MethodAtTarget::wall)},
                     {"classic_by_wall", pick_json(r, r.classic_wall, &MethodAtTarget::wall)},
                     {"ratio_evals", jnum(r.ratio_evals)},
                     {"ratio_wall", jnum(r.ratio_wall)},
                     {"methods", per}});
    }
    return a;
}

std::string equal_accuracy_text(const std::vector<EqualAccuracyRow>& rows) {
    std::string s;
    for (const EqualAccuracyRow& r : rows) {
        s += fmt::format(
            "  equal accuracy {:g}: evals table {} / classic {}: x{:.3g}; wall "
            "table {} / classic {}: x{:.3g}\n",
            r.target, pick_text(r, r.table_evals, &MethodAtTarget::evals, "", 1),
            pick_text(r, r.classic_evals, &MethodAtTarget::evals, "", 1), r.ratio_evals,
            pick_text(r, r.table_wall, &MethodAtTarget::wall, "us", 1e6),
            pick_text(r, r.classic_wall, &MethodAtTarget::wall, "us", 1e6), r.ratio_wall);
    }
    return s;
}

} // namespace demlab::studies
