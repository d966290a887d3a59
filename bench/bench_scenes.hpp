// Scenes shared by the benchmarks.
#pragma once
#include "common/laws.hpp"
#include "common/pair_values.hpp"
#include "common/scene.hpp"

#include <string>
#include <variant>

namespace demlab::bench {

// 8 balls of 1 kg, radius 1, each on its own floor contact, started 50 %
// above the static overlap (they oscillate and never leave contact).
inline Scene resting_balls(const Law& law, int balls, double end_time) {
    Scene s;
    s.name = "resting";
    s.dimension = 3;
    s.end_time = end_time;
    s.sample_dt = end_time;
    s.gravity = Vec3(0, -9.81, 0);
    Wall w;
    w.id = "floor";
    s.walls.push_back(w);
    // static overlap: elastic(x) = m g
    double lo = 0, hi = 1;
    for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double f = std::visit([&](const auto& l) { return l.elastic(mid); }, law);
        (f > 9.81 ? hi : lo) = mid;
    }
    for (int i = 0; i < balls; ++i) {
        Body b;
        b.id = "b" + std::to_string(i);
        b.mass = 1;
        b.radius = 1;
        b.x = Vec3(3.0 * i, 1.0 - 1.5 * lo, 0);
        s.bodies.push_back(b);
        Contact c;
        c.a = i;
        c.b = 0;
        c.b_is_wall = true;
        c.law = law;
        const PairValues pv = pair_values(s, c.key());
        c.m_eff = pv.m_eff;
        c.r_eff = pv.r_eff;
        s.contacts.push_back(c);
    }
    return s;
}

} // namespace demlab::bench
