// Scenes built in code that both the engine tests (tests/dem) and the
// reference-solver tests (tests/reference) run.
#pragma once
#include "common/scene.hpp"
#include "common/scene_builder.hpp"

#include <cmath>
#include <string>

namespace demlab::test {

/// n balls (mass m, radius r) stacked on the floor y = 0 under gravity g,
/// each dropped from just above its equilibrium; the linear law with damping
/// ratio zeta on every contact (it settles). Sampled at the end only. 2-D.
inline Scene stack(int n, double m, double r, double k, double zeta, double end_time,
                   double g = 9.81) {
    SceneBuilder b("stack", 2);
    b.end_time(end_time).sample_dt(end_time).gravity(Vec3(0, -g, 0)).wall("floor", Vec3::Zero());
    const auto id = [](int i) { return std::string(1, static_cast<char>('A' + i)); };
    for (int i = 0; i < n; ++i)
        b.body(id(i), m, r, Vec3(0, r + 2 * r * i + 1e-3 * r * (i + 1), 0));
    b.contact(id(0), "floor", Linear{k, 2 * zeta * std::sqrt(m * k), EndRule::overlap});
    for (int i = 0; i + 1 < n; ++i)
        b.contact(id(i + 1), id(i), Linear{k, 2 * zeta * std::sqrt(0.5 * m * k), EndRule::overlap});
    return b.build();
}

/// A and C (mass m, radius r) hit B (at rest between them) head on at the
/// same instant with equal speeds v, from surface gaps `gap`; elastic Hertz
/// (stiffness k). 2-D.
inline Scene sandwich(double m, double r, double k, double v, double gap) {
    const Law law = PowerLaw{k, 1.5, EndRule::overlap};
    return SceneBuilder("sandwich", 2)
        .end_time(0.05)
        .sample_dt(0.05)
        .body("A", m, r, Vec3(-2 * r - gap, 0, 0), Vec3(v, 0, 0))
        .body("B", m, r, Vec3::Zero())
        .body("C", m, r, Vec3(2 * r + gap, 0, 0), Vec3(-v, 0, 0))
        .contact("A", "B", law)
        .contact("C", "B", law)
        .build();
}

} // namespace demlab::test
