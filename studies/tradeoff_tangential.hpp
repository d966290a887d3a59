// `demlab tradeoff --measure tangential`: the trade-off of ONE frictional
// impact (a sphere on a plane wall, or two spheres, moving in a plane)
// scored against the frictional reference (reference/oblique.hpp) by the
// rebound's tangential velocity and spin. The many-body reference is
// frictionless, so this measure has its own reference: the scene becomes
// an oblique::Problem, solved once, and every run's bodies at end_time are
// compared with the reference's after the separation (no gravity: free
// flight keeps them). docs/tradeoff.md, "The tangential measure".
#pragma once
#include "common/scene.hpp"
#include "reference/oblique.hpp"

#include <span>
#include <string>

namespace demlab::studies {

/// The rebound's errors relative to the impact speed |v_a - v_b| at the
/// start: the centres' velocity along the onset's tangent t0 and r w, the
/// larger over the bodies (tangential); the velocity along n0 (normal).
struct TangentialErrors {
    double velocity = 0; // max over bodies |(v - v_ref) . t0| / speed
    double spin = 0;     // max over bodies r |w - w_ref| / speed
    double normal = 0;   // max over bodies |(v - v_ref) . n0| / speed
    double tangential() const { return std::max(velocity, spin); }
};

struct TangentialReference {
    reference::oblique::Problem problem;
    reference::oblique::Result result;
    double speed = 0;     // impact speed, m/s
    double wall_s = 0;    // the reference's solve
    double duration = 0;  // contact duration, s
    bool plane_z = false; // a 3-D scene: the bodies move in z = const, spin about z
};

/// The scene as one oblique impact, solved. InputError naming `flag` when
/// the scene is not one: frictionless, more than one contact rule or than
/// two bodies, gravity, rolling resistance, motion out of the x-y plane, a
/// wall not perpendicular to it, no contact, or a separation after
/// end_time. `scene` has its rules' laws calibrated (their targets met).
TangentialReference tangential_reference(const Scene& scene, const std::string& flag);

/// A run's bodies at end_time (ids 0, 1 as in the scene; ManySample order)
/// against the reference's rebound.
TangentialErrors tangential_errors(const TangentialReference& ref, std::span<const std::int32_t> id,
                                   std::span<const double> vx, std::span<const double> vy,
                                   std::span<const double> wz);

} // namespace demlab::studies
