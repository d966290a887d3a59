// Fill placement: radii and velocities drawn first (one fixed sequence per
// seed), then positions: lattice sites in x-fastest order, or random
// sequential addition checked against a cell grid (cell = 2 r_max, so every
// overlap lies within the 3^d cells around a trial position): O(count).
#include "common/fill.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace demlab {

namespace {

[[noreturn]] void fail(const FillSpec& s, const std::string& key, const std::string& what) {
    throw InputError(fmt::format("[[fill]] prefix = \"{}\": `{}`: {}", s.prefix, key, what));
}

void validate(const FillSpec& s) {
    if (s.dimension != 2 && s.dimension != 3) fail(s, "dimension", "expected 2 or 3");
    if (s.count < 1) fail(s, "count", fmt::format("expected an integer >= 1, got {}", s.count));
    if (!(s.radius_min > 0) || !(s.radius_max >= s.radius_min) || !std::isfinite(s.radius_max))
        fail(s, "radius",
             fmt::format("expected 0 < min <= max (finite, in m), got min = {}, max = {}",
                         s.radius_min, s.radius_max));
    if (!(s.density > 0) || !std::isfinite(s.density))
        fail(s, "density", fmt::format("expected a finite density > 0 kg/m^3, got {}", s.density));
    if (!(s.velocity_spread >= 0) || !std::isfinite(s.velocity_spread))
        fail(s, "velocity_spread", fmt::format("expected >= 0 m/s, got {}", s.velocity_spread));
    if (!s.velocity.allFinite()) fail(s, "velocity", "expected finite components (m/s)");
    static const char* axis[] = {"x", "y", "z"};
    for (int a = 0; a < s.dimension; ++a)
        if (!std::isfinite(s.region_min[a]) || !std::isfinite(s.region_max[a]) ||
            !(s.region_max[a] - s.region_min[a] >= 2 * s.radius_max))
            fail(s, "region",
                 fmt::format("expected min + 2 r_max <= max on axis {} (r_max = {} m), got min "
                             "= {}, max = {}",
                             axis[a], s.radius_max, s.region_min[a], s.region_max[a]));
}

// Sites per axis of the lattice: first site r_max from the region's face.
std::array<long long, 3> lattice_sites(const FillSpec& s) {
    const double h = lattice_spacing(s.radius_max);
    std::array<long long, 3> n{1, 1, 1};
    for (int a = 0; a < s.dimension; ++a) {
        const double free = s.region_max[a] - s.region_min[a] - 2 * s.radius_max;
        // at most 2^40 sites an axis (a count is below 2^31): the conversion
        // stays defined however wide the region
        n[static_cast<std::size_t>(a)] =
            static_cast<long long>(std::min(std::floor(free / h), 0x1p40)) + 1;
    }
    return n;
}

// Cells of side >= 2 r_max over the region, each a list of placed bodies.
struct Grid {
    Vec3 lo;
    std::array<long long, 3> n{1, 1, 1};
    Vec3 inv = Vec3::Zero();
    std::vector<std::int32_t> head, next;

    Grid(const FillSpec& s, std::size_t bodies) : lo(s.region_min) {
        double h = 2 * s.radius_max;
        for (;;) { // at most about 4 cells per body
            double cells = 1;
            for (int a = 0; a < s.dimension; ++a) {
                const double len = s.region_max[a] - s.region_min[a];
                // clamped before the conversion: a region many orders of
                // magnitude wider than the bodies has more cells than a long
                // long holds (the loop then coarsens the grid)
                n[static_cast<std::size_t>(a)] =
                    std::max(1LL, static_cast<long long>(std::min(std::floor(len / h), 1e15)));
                inv[a] = n[static_cast<std::size_t>(a)] / len;
                cells *= static_cast<double>(n[static_cast<std::size_t>(a)]);
            }
            if (cells <= 4.0 * static_cast<double>(bodies) + 64) break;
            h *= 1.25;
        }
        head.assign(static_cast<std::size_t>(n[0] * n[1] * n[2]), -1);
        next.reserve(bodies);
    }
    long long coord(const Vec3& x, int a) const {
        return std::clamp(static_cast<long long>((x[a] - lo[a]) * inv[a]), 0LL,
                          n[static_cast<std::size_t>(a)] - 1);
    }
    std::size_t index(long long cx, long long cy, long long cz) const {
        return static_cast<std::size_t>((cz * n[1] + cy) * n[0] + cx);
    }
    void insert(const Vec3& x, std::int32_t id) {
        const std::size_t c = index(coord(x, 0), coord(x, 1), coord(x, 2));
        next.push_back(head[c]);
        head[c] = id;
    }
};

bool overlaps(const Grid& g, const std::vector<Body>& placed, const Vec3& x, double r, int dim) {
    const long long c[3] = {g.coord(x, 0), g.coord(x, 1), g.coord(x, 2)};
    const long long dz = dim == 3 ? 1 : 0;
    for (long long z = std::max(0LL, c[2] - dz); z <= std::min(g.n[2] - 1, c[2] + dz); ++z)
        for (long long y = std::max(0LL, c[1] - 1); y <= std::min(g.n[1] - 1, c[1] + 1); ++y)
            for (long long xx = std::max(0LL, c[0] - 1); xx <= std::min(g.n[0] - 1, c[0] + 1); ++xx)
                for (std::int32_t b = g.head[g.index(xx, y, z)]; b >= 0;
                     b = g.next[static_cast<std::size_t>(b)]) {
                    const Body& o = placed[static_cast<std::size_t>(b)];
                    const double reach = r + o.radius;
                    if ((o.x - x).squaredNorm() < reach * reach) return true;
                }
    return false;
}

} // namespace

long long lattice_capacity(const FillSpec& s) {
    validate(s);
    const auto n = lattice_sites(s);
    // saturated at 2^62, above any count
    return static_cast<long long>(std::min(
        static_cast<double>(n[0]) * static_cast<double>(n[1]) * static_cast<double>(n[2]), 0x1p62));
}

std::vector<Body> fill_bodies(const FillSpec& s) {
    validate(s);
    const long long capacity = s.arrangement == Arrangement::lattice ? lattice_capacity(s) : -1;
    if (capacity >= 0 && s.count > capacity)
        fail(s, "count",
             fmt::format("{} bodies wanted, but a lattice of spacing {} m (2 r_max + a gap) fits "
                         "{} in the region",
                         s.count, lattice_spacing(s.radius_max), capacity));

    std::mt19937_64 rng(s.seed);
    auto draw = [&] { return unit_draw(rng()); };
    const auto count = static_cast<std::size_t>(s.count);
    std::vector<Body> bodies(count);
    for (std::size_t i = 0; i < count; ++i) {
        Body& b = bodies[i];
        b.radius =
            s.radius_min == s.radius_max
                ? s.radius_max
                : std::min(s.radius_max, s.radius_min + (s.radius_max - s.radius_min) * draw());
        b.mass = s.density * 4.0 / 3.0 * std::numbers::pi * b.radius * b.radius * b.radius;
        if (!std::isnormal(b.mass))
            fail(s, "density",
                 fmt::format("density {} kg/m^3 and radius {} m give a mass of {} kg; expected a "
                             "finite, normal double",
                             s.density, b.radius, b.mass));
        for (int a = 0; a < s.dimension; ++a)
            b.v[a] = s.velocity[a] + s.velocity_spread * (2 * draw() - 1);
    }

    if (s.arrangement == Arrangement::lattice) {
        const auto n = lattice_sites(s);
        const double h = lattice_spacing(s.radius_max);
        for (std::size_t i = 0; i < count; ++i) {
            const long long k = static_cast<long long>(i);
            const long long site[3] = {k % n[0], (k / n[0]) % n[1], k / (n[0] * n[1])};
            for (int a = 0; a < s.dimension; ++a)
                bodies[i].x[a] = s.region_min[a] + s.radius_max + h * static_cast<double>(site[a]);
        }
    } else {
        // Largest first: they are the hardest to fit once the region fills.
        std::stable_sort(bodies.begin(), bodies.end(),
                         [](const Body& a, const Body& b) { return a.radius > b.radius; });
        Grid grid(s, count);
        for (std::size_t i = 0; i < count; ++i) {
            Body& b = bodies[i];
            int attempt = 0;
            for (; attempt < fill_attempts_per_body; ++attempt) {
                for (int a = 0; a < s.dimension; ++a) {
                    const double lo = s.region_min[a] + b.radius, hi = s.region_max[a] - b.radius;
                    b.x[a] = std::min(hi, lo + (hi - lo) * draw());
                }
                if (!overlaps(grid, bodies, b.x, b.radius, s.dimension)) break;
            }
            if (attempt == fill_attempts_per_body)
                fail(s, "count",
                     fmt::format("{} bodies wanted, but random placement fitted {} ({} random "
                                 "positions for the next one all overlapped); lower `count`, "
                                 "enlarge `region` or use arrangement = \"lattice\"",
                                 s.count, i, fill_attempts_per_body));
            grid.insert(b.x, static_cast<std::int32_t>(i));
        }
    }
    for (std::size_t i = 0; i < count; ++i)
        bodies[i].id = s.prefix + std::to_string(i);
    return bodies;
}

} // namespace demlab
