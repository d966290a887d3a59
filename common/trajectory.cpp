#include "common/trajectory.hpp"

#include "common/budget.hpp"
#include "common/errors.hpp"

#include <fmt/core.h>

namespace demlab {
const char* to_string(EventKind k) {
    switch (k) {
    case EventKind::onset:
        return "onset";
    case EventKind::max_overlap:
        return "max_overlap";
    case EventKind::separation:
        return "separation";
    }
    return "?";
}
std::vector<double> sample_times(double end_time, double sample_dt) {
    std::vector<double> t;
    // Checked before the loop: a count past a long (sample_dt 1e-30) is
    // refused, not looped over. Callers bound the memory first
    // (check_trajectory_memory).
    const std::int64_t n = count_of(end_time, sample_dt, "sample interval");
    if (8.0 * static_cast<double>(n) > memory_budget(0))
        throw InputError(fmt::format("sample interval {:g} s: {} samples over {:g} s exceed the "
                                     "memory budget of {}",
                                     sample_dt, n, end_time, gigabytes(memory_budget(0))));
    t.reserve(static_cast<std::size_t>(n) + 2);
    for (std::int64_t k = 0;; ++k) {
        const double ts = static_cast<double>(k) * sample_dt;
        if (ts >= end_time * (1 - 1e-12)) break;
        t.push_back(ts);
    }
    t.push_back(end_time);
    return t;
}

} // namespace demlab
