// The table methods against the classic schemes at equal accuracy (issue
// 19, item 4): per target error, each method's cost interpolated to exactly
// that error along its ladder (pareto.hpp cost_at), in evaluations and in
// wall time, and the ratio of the cheapest classic scheme to the cheapest
// table method. Shared by the few-body and the many-body trade-off; the
// figures are in docs/zhang-whiten-reproduction.md and docs/table-method.md.
#pragma once
#include "studies/pareto.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace demlab::studies {

struct MethodAtTarget {
    std::string method;
    bool table = false; // one of the table methods
    EqualAccuracy evals, wall;
};

struct EqualAccuracyRow {
    double target = 0;
    std::vector<MethodAtTarget> methods; // every method, in the points' order
    // indices into methods: the cheapest of each family by each cost
    std::optional<std::size_t> table_evals, table_wall, classic_evals, classic_wall;
    double ratio_evals = 0, ratio_wall = 0; // classic / table; NaN when either is missing
};

/// `by_evals` and `by_wall`: the same points (same order) with the cost in
/// evaluations and in wall time.
std::vector<EqualAccuracyRow> equal_accuracy(const std::vector<ParetoPoint>& by_evals,
                                             const std::vector<ParetoPoint>& by_wall,
                                             const std::vector<double>& targets);

/// tradeoff.json `equal_accuracy`.
nlohmann::json equal_accuracy_json(const std::vector<EqualAccuracyRow>& rows);

/// The lines `demlab tradeoff` prints: one per target.
std::string equal_accuracy_text(const std::vector<EqualAccuracyRow>& rows);

} // namespace demlab::studies
