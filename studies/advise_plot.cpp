// advise.png (studies/advise.hpp): per method, the worst error over the
// quantiles against the cost per contact and simulated second, down the
// ladder; the target as a line, the usual rules' steps (verlet) as points.
#include "common/plot.hpp"
#include "studies/advise.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace demlab::studies::advise {

std::string plot(const AdviseResult& r, const std::string& image) {
    plot::Figure f;
    f.title = fmt::format("{}: worst error over the quantiles ({}), target {:g}", r.scene,
                          to_string(r.options.measure), r.options.target);
    f.xlabel = "cost: evaluations per contact per simulated second";
    f.ylabel =
        fmt::format("worst relative {} error over the quantiles", to_string(r.options.measure));
    f.logx = f.logy = true;
    // (method, dt) -> worst error and largest evaluations per step; a rung
    // with a failed quantile is left out
    struct Rung {
        double worst = 0, evals = 0;
        bool failed = false;
    };
    std::map<std::pair<std::string, double>, Rung> rungs;
    std::vector<std::string> order;
    for (const Point& p : r.points) {
        if (std::find(order.begin(), order.end(), p.method) == order.end())
            order.push_back(p.method);
        Rung& g = rungs[{p.method, p.dt}];
        g.failed = g.failed || !p.outcome.ok();
        if (p.outcome.ok())
            g.worst = std::max(g.worst, p.error), g.evals = std::max(g.evals, p.evals_per_step);
    }
    double lo = INFINITY, hi = 0;
    for (const std::string& m : order) {
        plot::Series s;
        s.name = m;
        for (auto it = rungs.rbegin(); it != rungs.rend(); ++it) // coarse to fine
            if (it->first.first == m && !it->second.failed && it->second.worst > 0) {
                const double cost = it->second.evals / it->first.second;
                s.x.push_back(cost);
                s.y.push_back(it->second.worst);
                lo = std::min(lo, cost);
                hi = std::max(hi, cost);
            }
        if (!s.x.empty()) f.series.push_back(std::move(s));
    }
    for (const Rule& rule : r.rules) {
        if (!std::isfinite(rule.dt) || !std::isfinite(rule.worst_error) || !(rule.worst_error > 0))
            continue;
        plot::Series s{fmt::format("{} (verlet)", rule.name),
                       {1 / rule.dt},
                       {rule.worst_error},
                       "points",
                       true};
        f.series.push_back(std::move(s));
    }
    if (hi > 0)
        f.series.push_back(
            {"target", {lo, hi}, {r.options.target, r.options.target}, "lines", true});
    return plot::render(f, image).message;
}

} // namespace demlab::studies::advise
