// Fill placement: counts, ids, no overlaps, every body inside the region,
// radii and velocities in their ranges, the same bodies for the same seed,
// and the "how many fit" errors.
#include "common/errors.hpp"
#include "common/fill.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

using namespace demlab;

namespace {

FillSpec spec(Arrangement a, int dim, long long count, double rmin, double rmax) {
    FillSpec s;
    s.prefix = "p";
    s.count = count;
    s.region_min = {-0.01, 0.0, 0.02};
    s.region_max = {0.01, 0.015, 0.03};
    s.arrangement = a;
    s.radius_min = rmin;
    s.radius_max = rmax;
    s.density = 2500;
    s.velocity = {0.1, -0.2, 0.3};
    s.velocity_spread = 0.05;
    s.seed = 42;
    s.dimension = dim;
    return s;
}

// Every property a fill promises, by brute force over all pairs.
void check_fill(const FillSpec& s, const std::vector<Body>& bodies) {
    REQUIRE(bodies.size() == static_cast<std::size_t>(s.count));
    std::size_t overlaps = 0, outside = 0, bad_radius = 0, bad_velocity = 0, bad_mass = 0;
    for (std::size_t i = 0; i < bodies.size(); ++i) {
        const Body& b = bodies[i];
        CHECK(b.id == "p" + std::to_string(i));
        if (!(b.radius >= s.radius_min && b.radius <= s.radius_max)) ++bad_radius;
        const double m = s.density * 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius, 3);
        if (std::abs(b.mass - m) > 1e-14 * m) ++bad_mass;
        for (int a = 0; a < 3; ++a) {
            if (a < s.dimension) {
                if (!(b.x[a] - b.radius >= s.region_min[a] && b.x[a] + b.radius <= s.region_max[a]))
                    ++outside;
                if (!(std::abs(b.v[a] - s.velocity[a]) <= s.velocity_spread)) ++bad_velocity;
            } else if (b.x[a] != 0 || b.v[a] != 0) {
                ++outside;
            }
        }
        for (std::size_t j = i + 1; j < bodies.size(); ++j)
            if ((bodies[j].x - b.x).norm() < b.radius + bodies[j].radius) ++overlaps;
    }
    CHECK(overlaps == 0);
    CHECK(outside == 0);
    CHECK(bad_radius == 0);
    CHECK(bad_velocity == 0);
    CHECK(bad_mass == 0);
}

} // namespace

TEST_CASE("fills place their count without overlap inside the region") {
    for (Arrangement a : {Arrangement::lattice, Arrangement::random})
        for (int dim : {2, 3})
            for (double ratio : {1.0, 3.0, 10.0}) {
                const double rmax = 0.0005;
                const long long count = dim == 3 ? 700 : 150;
                const FillSpec s = spec(a, dim, count, rmax / ratio, rmax);
                INFO((a == Arrangement::lattice ? "lattice" : "random")
                     << ", " << dim << "-D, radius ratio " << ratio);
                const auto bodies = fill_bodies(s);
                check_fill(s, bodies);
                // Deterministic by seed; another seed moves the bodies.
                const auto again = fill_bodies(s);
                bool same = true;
                for (std::size_t i = 0; i < bodies.size(); ++i)
                    same = same && bodies[i].x == again[i].x && bodies[i].v == again[i].v &&
                           bodies[i].radius == again[i].radius;
                CHECK(same);
                FillSpec other = s;
                other.seed = 43;
                const auto moved = fill_bodies(other);
                CHECK(moved[0].v != bodies[0].v);
                if (a == Arrangement::random) CHECK(moved[0].x != bodies[0].x);
            }
}

TEST_CASE("a lattice fills exactly its capacity and says how many fit") {
    FillSpec s = spec(Arrangement::lattice, 3, 1, 0.0005, 0.0005);
    // Sites per axis: one at r_max from the face, then as many spacings as fit.
    const double h = lattice_spacing(0.0005);
    long long want = 1;
    for (int a = 0; a < 3; ++a)
        want *= static_cast<long long>(
                    std::floor((s.region_max[a] - s.region_min[a] - 2 * 0.0005) / h)) +
                1;
    REQUIRE(lattice_capacity(s) == want);
    s.count = want;
    check_fill(s, fill_bodies(s));
    s.count = want + 1;
    try {
        fill_bodies(s);
        FAIL("no error for a count above the lattice's capacity");
    } catch (const InputError& e) {
        CHECK_THAT(e.what(), Catch::Contains("prefix = \"p\"") && Catch::Contains("`count`") &&
                                 Catch::Contains("fits " + std::to_string(want)));
    }
}

TEST_CASE("random placement that cannot place its count says how many it placed") {
    // 3000 spheres at a volume fraction of about 0.8: beyond random packing.
    FillSpec s = spec(Arrangement::random, 3, 3000, 0.0005, 0.0005);
    s.region_min = {0, 0, 0};
    s.region_max = {0.0125, 0.0125, 0.01};
    try {
        fill_bodies(s);
        FAIL("no error for a count beyond random packing");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK_THAT(m, Catch::Contains("random placement fitted") && Catch::Contains("`count`"));
        // The number placed: a fill of that many works and is complete.
        const auto at = m.find("fitted ") + 7;
        const long long placed = std::stoll(m.substr(at));
        CHECK(placed > 500);
        CHECK(placed < 3000);
        s.count = placed;
        check_fill(s, fill_bodies(s));
    }
}

TEST_CASE("bad fill values are InputErrors naming the key") {
    struct Case {
        const char* key;
        void (*change)(FillSpec&);
    };
    const Case cases[] = {
        {"`count`", [](FillSpec& s) { s.count = 0; }},
        {"`radius`", [](FillSpec& s) { s.radius_min = 0; }},
        {"`radius`", [](FillSpec& s) { s.radius_min = 2 * s.radius_max; }},
        {"`density`", [](FillSpec& s) { s.density = -1; }},
        {"`density`", [](FillSpec& s) { s.density = 1e-320; }},
        {"`velocity_spread`", [](FillSpec& s) { s.velocity_spread = NAN; }},
        {"`velocity`", [](FillSpec& s) { s.velocity[1] = INFINITY; }},
        {"`region`", [](FillSpec& s) { s.region_max[2] = s.region_min[2]; }},
        {"`region`", [](FillSpec& s) { s.region_max[0] = s.region_min[0] + s.radius_max; }},
        {"`dimension`", [](FillSpec& s) { s.dimension = 1; }},
    };
    for (const Case& c : cases) {
        FillSpec s = spec(Arrangement::random, 3, 10, 0.0004, 0.0005);
        c.change(s);
        INFO(c.key);
        CHECK_THROWS_WITH(fill_bodies(s), Catch::Contains(c.key) && Catch::Contains("[[fill]]"));
    }
}

// (No square bracket in a test name: CMake would read it as a bracket and
// merge every later test of the file into one ctest entry.)
TEST_CASE("the unit draw maps the top 53 bits to the unit interval, 1 excluded") {
    CHECK(unit_draw(0) == 0.0);
    CHECK(unit_draw(~0ULL) == 1.0 - 0x1.0p-53);
    CHECK(unit_draw(1ULL << 63) == 0.5);
    // mt19937_64's 10000th output is fixed by the standard: the first draws
    // of a fill cannot change with the library.
    std::mt19937_64 g;
    g.discard(9999);
    CHECK(g() == 9981545732273789042ULL);
}

TEST_CASE("a region vastly wider than its bodies places them without overflowing the grid") {
    // found by fuzz_scene: a region 1e65 wide with millimetre spheres made the
    // cell count overflow the integer it was converted to
    FillSpec s = spec(Arrangement::random, 3, 20, 1e-3, 1e-3);
    s.region_min = {-1e65, -1e65, -1e65};
    s.region_max = {1e65, 1e65, 1e65};
    check_fill(s, fill_bodies(s));
    s.arrangement = Arrangement::lattice; // the capacity saturates instead of wrapping
    CHECK(lattice_capacity(s) == static_cast<long long>(0x1p62));
}
