// The memory budget of a run's samples, checked from the sample interval
// itself (before the count is formed), so that an interval of 1e-30 s is
// refused with its memory estimate rather than as an impossible count.
#pragma once
#include <cstddef>
#include <string>

namespace demlab {

/// Refuses (InputError) the samples of [0, end_time] every sample_dt for
/// `bodies` bodies when their estimated memory (common/budget.hpp
/// trajectory_bytes) exceeds `max_bytes` (0: the default budget), or their
/// count is not a count. `source` names where the interval came from
/// ("--sample 1e-30 s" or "FILE: sample_interval = 1e-12 s").
void check_sample_memory(double end_time, double sample_dt, std::size_t bodies, int dimension,
                         double max_bytes, const std::string& source);

} // namespace demlab
