// Helpers of the frictional many-body reference's tests (test_many_friction,
// test_many_rolling): a detected rule with friction, the energy balance of a
// report and a scene's end state solved under given options.
#pragma once
#include "common/friction.hpp"
#include "common/scene.hpp"
#include "reference/many.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace demlab::test {

inline ContactRule rule(ContactRule::Kind kind, int wall, const Law& law, const Friction& fr) {
    ContactRule r;
    r.kind = kind;
    r.wall = wall;
    r.law = law;
    r.friction = fr;
    r.where = "test rule";
    return r;
}

// kinetic + rotational + gravity - W_n - W_t at the end minus at the start.
inline double balance(const reference::ManyReport& rep) {
    const reference::ManyEnergy &e0 = rep.energy.front(), &e1 = rep.energy.back();
    return e1.kinetic + e1.rotational + e1.gravity - rep.work_normal - rep.work_tangential -
           (e0.kinetic + e0.rotational + e0.gravity);
}

// The end state (positions, velocities, r w over 1 mm and 0.3 m/s).
inline std::vector<double> end_state(const Scene& s, const reference::ManyOptions& opt) {
    reference::ManyReport q;
    const Result x = reference::solve_many(s, opt, &q);
    std::vector<double> out;
    const std::size_t last = x.trajectory.samples() - 1;
    for (std::size_t i = 0; i < s.bodies.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            out.push_back(x.trajectory.pos(last, i)[k] / 1e-3);
            out.push_back(x.trajectory.vel(last, i)[k] / 0.3);
            out.push_back(q.spin[i][k] * 1e-3 / 0.3);
        }
    return out;
}

inline double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (std::size_t j = 0; j < a.size(); ++j)
        d = std::max(d, std::abs(a[j] - b[j]));
    return d;
}

} // namespace demlab::test
