// Scenes built in code for the reference-solver tests (no files needed).
#pragma once
#include "common/scene.hpp"
#include "common/scene_builder.hpp"
#include "shared_scenes.hpp"

#include <numbers>

namespace demlab::test {

inline double sphere_mass(double density, double radius) {
    return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

/// A ball of mass m and radius r moving along -y towards the wall y = 0,
/// its surface `gap` above it, at speed v. 2-D.
inline Scene ball_on_wall(const Law& law, double m, double r, double v, double gap, double end_time,
                          double sample_dt, Vec3 gravity = Vec3::Zero(),
                          Vec3 offset = Vec3::Zero()) {
    return SceneBuilder("ball-on-wall", 2)
        .end_time(end_time)
        .sample_dt(sample_dt)
        .gravity(gravity)
        .body("ball", m, r, offset + Vec3(0, r + gap, 0), Vec3(0, -v, 0))
        .wall("floor", offset)
        .contact("ball", "floor", law)
        .build();
}

/// Danby's test: particle p (radius rp, mass m) at speed v towards the
/// particle q (radius rq, mass mq: immovable unless given) at `offset`,
/// surface gap `gap`. 2-D.
inline Scene two_spheres(const Law& law, double m, double rp, double rq, double v, double gap,
                         double end_time, double sample_dt, Vec3 offset = Vec3::Zero(),
                         double mq = infinite_mass) {
    return SceneBuilder("two-spheres", 2)
        .end_time(end_time)
        .sample_dt(sample_dt)
        .body("p", m, rp, offset + Vec3(0, rp + rq + gap, 0), Vec3(0, -v, 0))
        .body("q", mq, rq, offset)
        .contact("p", "q", law)
        .build();
}

} // namespace demlab::test
