// The Pareto front of error against cost and the cheapest choice for a
// target error: plain functions over points, so the tests can check them on
// hand-made sets (tests/studies/test_pareto.cpp).
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace demlab::studies {

/// One measured (method, step) point. `failed` points (a numerical failure,
/// a non-finite figure, an error above the instability bound) are kept in
/// the outputs but never on a front nor chosen.
struct ParetoPoint {
    std::string method;
    double dt = 0;
    double error = 0;
    double cost = 0;
    bool failed = false;
};

/// Whether p may take part: not failed, error and cost finite, cost > 0,
/// error >= 0.
bool usable(const ParetoPoint& p);

/// Indices of the non-dominated usable points, by increasing cost (and so
/// decreasing error). q dominates p when q.cost <= p.cost and q.error <=
/// p.error with at least one strict. Exact ties (same cost and error) keep
/// the first in input order only.
std::vector<std::size_t> pareto_front(const std::vector<ParetoPoint>& points);

/// The cheapest usable point with error <= target, and the runner-up: the
/// cheapest usable point of a different method meeting the target.
/// cost_ratio = runner_up cost / best cost (>= 1; NaN without runner-up).
/// Ties in cost go to the smaller error, then to the first in input order.
struct Choice {
    double target = 0;
    std::optional<std::size_t> best;
    std::optional<std::size_t> runner_up;
    double cost_ratio = 0;
};
Choice cheapest_for(const std::vector<ParetoPoint>& points, double target);

/// The cheapest usable point of one method meeting the target (nullopt: the
/// method never does).
std::optional<std::size_t> cheapest_of(const std::vector<ParetoPoint>& points,
                                       const std::string& method, double target);

/// One method's cost at exactly the target error, interpolated along its
/// ladder. The method's usable points in order of decreasing step (the
/// ladder's order, so that noisy wall times do not reorder it): the first
/// point whose error meets the target and the coarser one before it bracket
/// the target, and the cost is interpolated linearly in log error - log
/// cost between them. No extrapolation: when the coarsest usable point
/// already meets the target its cost is returned as an upper bound
/// (`bound`); a method that never meets it gives NaN.
struct EqualAccuracy {
    double cost = 0;      // NaN: the target is not reached
    bool bound = false;   // the coarsest point meets it: cost is an upper bound
    double dt_coarse = 0; // the bracket's steps (both the point's when bound)
    double dt_fine = 0;
};
EqualAccuracy cost_at(const std::vector<ParetoPoint>& points, const std::string& method,
                      double target);

} // namespace demlab::studies
