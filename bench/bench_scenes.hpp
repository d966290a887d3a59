// Scenes shared by the benchmarks.
#pragma once
#include "common/laws.hpp"
#include "common/scene.hpp"
#include "common/scene_builder.hpp"

#include <string>
#include <variant>

namespace demlab::bench {

// `balls` balls of 1 kg, radius 1, 3 m apart, each on its own floor contact,
// started at 1.5 times the static overlap (they oscillate and never leave
// contact).
inline Scene resting_balls(const Law& law, int balls, double end_time) {
    SceneBuilder s("resting");
    s.end_time(end_time).sample_dt(end_time).gravity(Vec3(0, -9.81, 0)).wall("floor", Vec3::Zero());
    // static overlap: elastic(x) = m g
    double lo = 0, hi = 1;
    for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double f = std::visit([&](const auto& l) { return l.elastic(mid); }, law);
        (f > 9.81 ? hi : lo) = mid;
    }
    for (int i = 0; i < balls; ++i) {
        const std::string id = "b" + std::to_string(i);
        s.body(id, 1, 1, Vec3(3.0 * i, 1.0 - 1.5 * lo, 0)).contact(id, "floor", law);
    }
    return s.build();
}

} // namespace demlab::bench
