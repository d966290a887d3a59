// Free flight and candidate pairs of the many-body reference (many.hpp):
// the cell grid that finds the pairs within reach in a window, and the
// closed-form tests that tell whether a pair of free bodies (or a body and a
// wall) can touch within it.
#pragma once
#include "common/scene.hpp"
#include "common/vec.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace demlab::reference::detail {

/// Bodies i < j whose centres are closer than ri + rj + skin, j taken at
/// its periodic image x_j + shift * L nearest to x_i.
struct Candidate {
    int i = 0, j = 0;
    std::array<std::int8_t, 3> shift{0, 0, 0};
};

/// Every candidate pair of the bodies at positions x (wrapped into the
/// periodic axes), sorted by (i, j). Cells of side >= 2 r_max + skin over
/// the scene's box (or the bodies' bounding box). Pairs of two fixed bodies
/// are left out. InputError naming 'periodic' when a periodic axis is not
/// longer than 2 (2 r_max + skin) (two images of one pair within reach).
std::vector<Candidate> candidate_pairs(const Scene& scene, const std::vector<Vec3>& x, double skin);

/// The image vector of a candidate's j: shift * box length per axis.
Vec3 image_offset(const Scene& scene, const Candidate& c);

/// Whether two bodies at distance vector d = x_a - x_b with relative
/// velocity dv and relative acceleration da (0 for two free bodies under one
/// gravity: the relative motion is then linear and the test exact) can come
/// within R within time T. Conservative: true when in doubt.
bool pair_may_touch(const Vec3& d, const Vec3& dv, const Vec3& da, double R, double T);

/// The same for a body at signed distance s from a plane, normal speed vn
/// and normal acceleration an (a quadratic, exact): can s(t) <= r in [0, T]?
bool wall_may_touch(double s, double vn, double an, double r, double T);

/// Closed-form free flight: position and velocity t after (x, v) under g.
inline Vec3 flight_x(const Vec3& x, const Vec3& v, const Vec3& g, double t) {
    return x + v * t + 0.5 * t * t * g;
}
inline Vec3 flight_v(const Vec3& v, const Vec3& g, double t) {
    return v + t * g;
}

} // namespace demlab::reference::detail
