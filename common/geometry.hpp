// Contact kinematics shared by the reference solver and the engine.
#pragma once
#include "common/scene.hpp"

#include <algorithm>
#include <cmath>

namespace demlab {

/// Normal overlap x, overlap rate v (> 0 approaching) and unit normal n
/// pointing from b towards a, for body a against body or wall b.
struct Kinematics {
    double overlap;
    double rate;
    Vec3 n;
};

/// Sphere-sphere: x = ra + rb - |xa - xb|.
inline Kinematics sphere_sphere(const Vec3& xa, const Vec3& va, double ra, const Vec3& xb,
                                const Vec3& vb, double rb) {
    Vec3 d = xa - xb;
    double dist = d.norm();
    Vec3 n = dist > 0 ? Vec3(d / dist) : Vec3(Vec3::UnitY());
    return {ra + rb - dist, -(va - vb).dot(n), n};
}

/// Sphere-plane: x = r - signed distance of the centre from the plane
/// (signed, so a centre below the plane is a deeper overlap, never a
/// contact turned inside out).
inline Kinematics sphere_wall(const Vec3& xa, const Vec3& va, double ra, const Wall& w) {
    double dist = (xa - w.point).dot(w.normal);
    return {ra - dist, -va.dot(w.normal), w.normal};
}

/// a b / (a + b), the effective mass or radius of a pair (an infinite one
/// counts as absent). While a b and a + b are normal doubles this is the
/// plain formula; otherwise (masses near 1e300 or 1e-300) the same value as
/// lo / (1 + lo/hi), which forms no product: 1 + lo/hi is in [1, 2], so the
/// result neither overflows nor underflows unless the smaller value is
/// within a factor 2 of the double range's end.
inline double harmonic_pair(double a, double b) {
    if (std::isinf(a)) return b;
    if (std::isinf(b)) return a;
    const double p = a * b, s = a + b;
    if (std::isnormal(p) && std::isfinite(s)) return p / s;
    const double lo = std::min(a, b), hi = std::max(a, b);
    return lo / (1 + lo / hi);
}
inline double effective_mass(double ma, double mb) {
    return harmonic_pair(ma, mb);
}
inline double effective_radius(double ra, double rb) {
    return harmonic_pair(ra, rb);
}

} // namespace demlab
