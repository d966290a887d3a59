#include "common/trajectory.hpp"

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
    for (long k = 0;; ++k) {
        const double ts = static_cast<double>(k) * sample_dt;
        if (ts >= end_time * (1 - 1e-12)) break;
        t.push_back(ts);
    }
    t.push_back(end_time);
    return t;
}

} // namespace demlab
