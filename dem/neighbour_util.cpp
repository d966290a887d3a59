// The cheap companions of the neighbour search: the rebuild criterion, the
// body-wall candidates and the spatial reordering of the bodies.
#include "common/errors.hpp"
#include "dem/neighbour.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace demlab::dem {

double max_displacement_sq(const SpheresView& now, std::span<const double> x0,
                           std::span<const double> y0, std::span<const double> z0) {
    const std::size_t n = now.size();
    if (x0.size() != n || y0.size() != n || z0.size() != now.z.size() || now.x.size() != n ||
        now.y.size() != n)
        throw InputError("neighbour search: displacement check over arrays of different lengths");
    // No early exit: a branch-free max over contiguous arrays vectorises,
    // and the whole pass costs about a nanosecond per body.
    double m = 0;
    if (now.z.empty()) {
        for (std::size_t i = 0; i < n; ++i) {
            const double dx = now.x[i] - x0[i], dy = now.y[i] - y0[i];
            m = std::max(m, dx * dx + dy * dy);
        }
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            const double dx = now.x[i] - x0[i], dy = now.y[i] - y0[i], dz = now.z[i] - z0[i];
            m = std::max(m, dx * dx + dy * dy + dz * dz);
        }
    }
    return m;
}

std::vector<WallCandidate> wall_candidates(const SpheresView& s, std::span<const Wall> walls,
                                           double skin) {
    std::vector<WallCandidate> out;
    const std::size_t n = s.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3 x(s.x[i], s.y[i], s.z.empty() ? 0.0 : s.z[i]);
        const double reach = s.radius[i] + skin;
        for (std::size_t w = 0; w < walls.size(); ++w) {
            const Wall& wall = walls[w];
            const Vec3 rel = x - wall.point;
            const double dist = rel.dot(wall.normal);
            if (!(dist < reach)) continue;
            if (std::isfinite(wall.half_width)) {
                const double in_plane = (rel - dist * wall.normal).norm();
                if (!(in_plane <= wall.half_width + reach)) continue;
            }
            out.push_back({static_cast<std::int32_t>(i), static_cast<std::int32_t>(w)});
        }
    }
    return out;
}

namespace {
// Spreads the low 21 bits of v to every third bit (3-D Morton code).
std::uint64_t spread3(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}
// Spreads the low 32 bits of v to every second bit (2-D Morton code).
std::uint64_t spread2(std::uint64_t v) {
    v &= 0xffffffff;
    v = (v | v << 16) & 0x0000ffff0000ffffULL;
    v = (v | v << 8) & 0x00ff00ff00ff00ffULL;
    v = (v | v << 4) & 0x0f0f0f0f0f0f0f0fULL;
    v = (v | v << 2) & 0x3333333333333333ULL;
    v = (v | v << 1) & 0x5555555555555555ULL;
    return v;
}
} // namespace

std::vector<std::int32_t> locality_order(const SpheresView& s, int dimension, double cell) {
    const std::size_t n = s.size();
    if (!(cell > 0) || !std::isfinite(cell))
        throw InputError("neighbour search: the reordering cell size must be finite and > 0");
    std::vector<std::int32_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    if (n == 0) return order;
    const bool three = dimension == 3 && !s.z.empty();
    double lo[3] = {INFINITY, INFINITY, INFINITY};
    for (std::size_t i = 0; i < n; ++i) {
        lo[0] = std::min(lo[0], s.x[i]);
        lo[1] = std::min(lo[1], s.y[i]);
        if (three) lo[2] = std::min(lo[2], s.z[i]);
    }
    // Cell coordinates relative to the lowest body, saturated to the code's
    // bits (bodies beyond share the last cell: still a valid order).
    const double top = three ? 2097151.0 : 4294967295.0;
    auto coord = [&](double v, double l) {
        return static_cast<std::uint64_t>(std::clamp(std::floor((v - l) / cell), 0.0, top));
    };
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t cx = coord(s.x[i], lo[0]), cy = coord(s.y[i], lo[1]);
        key[i] = three ? spread3(cx) | spread3(cy) << 1 | spread3(coord(s.z[i], lo[2])) << 2
                       : spread2(cx) | spread2(cy) << 1;
    }
    std::stable_sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
        return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
    });
    return order;
}

} // namespace demlab::dem
