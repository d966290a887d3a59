// Pareto front and cheapest choice (studies/pareto.hpp).
#include "studies/pareto.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace demlab::studies {

bool usable(const ParetoPoint& p) {
    return !p.failed && std::isfinite(p.error) && std::isfinite(p.cost) && p.cost > 0 &&
           p.error >= 0;
}

std::vector<std::size_t> pareto_front(const std::vector<ParetoPoint>& points) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (usable(points[i])) order.push_back(i);
    // Increasing cost, then increasing error, then input order: a sweep
    // keeps a point only when its error is strictly below every cheaper or
    // equally cheap point's kept so far.
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (points[a].cost != points[b].cost) return points[a].cost < points[b].cost;
        return points[a].error < points[b].error;
    });
    std::vector<std::size_t> front;
    double best_error = std::numeric_limits<double>::infinity();
    for (std::size_t i : order) {
        if (points[i].error < best_error) {
            front.push_back(i);
            best_error = points[i].error;
        }
    }
    return front;
}

namespace {
bool better(const ParetoPoint& a, const ParetoPoint& b) { // a strictly preferred to b
    if (a.cost != b.cost) return a.cost < b.cost;
    return a.error < b.error;
}

std::optional<std::size_t> cheapest_if(const std::vector<ParetoPoint>& points, double target,
                                       const auto& accept) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const ParetoPoint& p = points[i];
        if (!usable(p) || !(p.error <= target) || !accept(p)) continue;
        if (!best || better(p, points[*best])) best = i;
    }
    return best;
}
} // namespace

Choice cheapest_for(const std::vector<ParetoPoint>& points, double target) {
    Choice c;
    c.target = target;
    c.cost_ratio = std::numeric_limits<double>::quiet_NaN();
    c.best = cheapest_if(points, target, [](const ParetoPoint&) { return true; });
    if (!c.best) return c;
    const std::string& m = points[*c.best].method;
    c.runner_up = cheapest_if(points, target, [&](const ParetoPoint& p) { return p.method != m; });
    if (c.runner_up) c.cost_ratio = points[*c.runner_up].cost / points[*c.best].cost;
    return c;
}

std::optional<std::size_t> cheapest_of(const std::vector<ParetoPoint>& points,
                                       const std::string& method, double target) {
    return cheapest_if(points, target, [&](const ParetoPoint& p) { return p.method == method; });
}

EqualAccuracy cost_at(const std::vector<ParetoPoint>& points, const std::string& method,
                      double target) {
    EqualAccuracy e;
    e.cost = e.dt_coarse = e.dt_fine = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::size_t> ladder;
    for (std::size_t i = 0; i < points.size(); ++i)
        if (points[i].method == method && usable(points[i])) ladder.push_back(i);
    std::stable_sort(ladder.begin(), ladder.end(),
                     [&](std::size_t a, std::size_t b) { return points[a].dt > points[b].dt; });
    for (std::size_t k = 0; k < ladder.size(); ++k) {
        const ParetoPoint& fine = points[ladder[k]];
        if (!(fine.error <= target)) continue;
        e.dt_fine = fine.dt;
        if (k == 0 || !(fine.error > 0)) {
            e.cost = fine.cost;
            e.bound = k == 0;
            e.dt_coarse = k == 0 ? fine.dt : points[ladder[k - 1]].dt;
            return e;
        }
        const ParetoPoint& coarse = points[ladder[k - 1]];
        e.dt_coarse = coarse.dt;
        const double s = (std::log(target) - std::log(coarse.error)) /
                         (std::log(fine.error) - std::log(coarse.error));
        e.cost =
            std::exp(std::log(coarse.cost) + s * (std::log(fine.cost) - std::log(coarse.cost)));
        return e;
    }
    return e;
}

} // namespace demlab::studies
