// Small statistics shared by the studies.
#pragma once
#include <algorithm>
#include <limits>
#include <vector>

namespace demlab::studies {

/// Median of v (NaN when v is empty).
inline double median(std::vector<double> v) {
    if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace demlab::studies
