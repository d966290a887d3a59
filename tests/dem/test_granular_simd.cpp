// The vector kernels of the frictional pair loop (dem/granular_friction_simd.hpp)
// against the scalar loop: whole runs of an agitated frictional bed, in
// which contacts open, slip, stick and end, give the same bits on every
// kernel this CPU has, on one and two threads, for both end rules and both
// tangential springs.
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "dem/granular.hpp"
#include "dem/granular_friction_simd.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <vector>

using namespace demlab;

namespace {

// An environment variable set for one scope (unset: nullptr)
struct EnvOverride {
    const char* key;
    EnvOverride(const char* k, const char* value) : key(k) {
        if (value)
            setenv(key, value, 1);
        else
            unsetenv(key);
    }
    ~EnvOverride() { unsetenv(key); }
    EnvOverride(const EnvOverride&) = delete;
    EnvOverride& operator=(const EnvOverride&) = delete;
};

// 158 spheres of r = 1 mm on a lattice of spacing 2 r (1 + 5e-7), ten
// layers in a box periodic in x and z, on a floor, with velocities of +-0.3
// m/s: lasting contacts from the first steps, which collisions open and end.
// (Not a multiple of four: the vector kick's groups leave bodies to the
// scalar pass.)
Scene agitated_bed(EndRule end, Tangential model) {
    const double a = 2e-3 * (1 + 0.5e-6), side = 4 * a;
    FillSpec f;
    f.prefix = "p";
    f.count = 158;
    f.region_min = Vec3::Zero();
    f.region_max = Vec3(side, 11 * a, side);
    f.arrangement = Arrangement::lattice;
    f.radius_min = f.radius_max = 1e-3;
    f.density = 2500;
    f.velocity_spread = 0.3;
    f.seed = 11;
    Scene s;
    s.name = "agitated";
    s.source = "agitated bed (built in code)";
    s.end_time = 2e-3;
    s.sample_dt = 1e-3;
    s.gravity = Vec3(0, -9.81, 0);
    s.bodies = fill_bodies(f);
    s.box = Box{Vec3::Zero(), Vec3(side, 14 * a, side), {true, false, true}};
    s.detected = true;
    Wall floor;
    floor.id = "floor";
    s.walls.push_back(floor);
    Friction fr;
    fr.mu = 0.3;
    fr.model = model;
    fr.kt = model == Tangential::mindlin ? 1e7 : 2e3;
    fr.damping = 0.4;
    ContactRule pairs;
    pairs.law = Tsuji{.k = 8e6, .a = 0.3, .end = end};
    pairs.friction = fr;
    pairs.where = "test rule";
    s.rules.push_back(pairs);
    ContactRule wall = pairs;
    wall.kind = ContactRule::Kind::bodies_with_wall;
    wall.wall = 0;
    s.rules.push_back(wall);
    return s;
}

struct Outcome {
    std::vector<double> state; // every sample: x, y, z, v, w per body in scene order
    std::vector<double> episodes;
    long lane_pairs = 0;
    long sorts = 0;
};

// far: DEMLAB_FRICTION_FAR_BODIES (nullptr: the default threshold, which
// these scenes are far below; "0": the prefetches and streamed stores of
// beds beyond the caches)
// reorder: ManyOptions::reorder_every (0: no memory sorts)
Outcome run(const Scene& s, const char* kernel, int threads, const char* far = nullptr,
            long reorder = 0) {
    const EnvOverride use("DEMLAB_FRICTION_KERNEL", kernel);
    const EnvOverride far_from("DEMLAB_FRICTION_FAR_BODIES", far);
    dem::ManyOptions o;
    o.dt = 2e-6;
    o.threads = threads;
    o.reorder_every = reorder;
    o.keep_episodes = true;
    Outcome out;
    const dem::ManyResult r = dem::run_many(s, o, [&](const dem::ManySample& m) {
        std::vector<double> st(m.id.size() * 9);
        for (std::size_t k = 0; k < m.id.size(); ++k) {
            double* q = st.data() + 9 * static_cast<std::size_t>(m.id[k]);
            q[0] = m.x[k], q[1] = m.y[k], q[2] = m.z[k], q[3] = m.vx[k], q[4] = m.vy[k];
            q[5] = m.vz[k], q[6] = m.wx[k], q[7] = m.wy[k], q[8] = m.wz[k];
        }
        out.state.insert(out.state.end(), st.begin(), st.end());
    });
    for (const Episode& e : r.result.episodes)
        out.episodes.insert(out.episodes.end(),
                            {double(e.pair.a), double(e.pair.b), double(e.pair.wall), e.onset,
                             e.separation, e.impact_speed, e.rebound_speed, e.max_overlap,
                             e.t_max_overlap});
    out.lane_pairs = r.friction_lane_pairs;
    out.sorts = r.sorts;
    return out;
}

std::vector<const char*> vector_kernels() {
    std::vector<const char*> v;
    if (__builtin_cpu_supports("avx2")) v.push_back("avx2");
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("avx512f")) v.push_back("avx512");
    return v;
}

} // namespace

TEST_CASE("The vector friction kernels give the scalar loop's bits", "[granular][friction]") {
    const auto [end, model] = GENERATE(std::pair{EndRule::overlap, Tangential::mindlin},
                                       std::pair{EndRule::force, Tangential::linear});
    const Scene s = agitated_bed(end, model);
    const Outcome scalar = run(s, "scalar", 1);
    REQUIRE(scalar.lane_pairs == 0);
    REQUIRE(scalar.episodes.size() > 50); // contacts open and end throughout
    for (const char* kernel : vector_kernels()) {
        INFO(kernel);
        for (int threads : {1, 2})
            for (const char* far : {static_cast<const char*>(nullptr), "0"}) {
                INFO(threads << " threads, far bodies from " << (far ? far : "the default"));
                const Outcome v = run(s, kernel, threads, far);
                CHECK(v.lane_pairs > 50000); // over 50 touching pairs a step on the vector kernel
                CHECK(v.state == scalar.state);
                CHECK(v.episodes == scalar.episodes);
            }
    }
}

TEST_CASE("The vector kick keeps the scalar bits with memory sorts, rolling resistance and fixed "
          "bodies",
          "[granular][friction]") {
    // Rolling resistance sends the pairs to the scalar loop but not the
    // kick, and makes it write the predicted angular velocities; the sorts
    // permute kin between the kick and the forces; the fixed bodies' kin is
    // packed apart from the kick's.
    Scene s = agitated_bed(EndRule::overlap, Tangential::mindlin);
    for (ContactRule& r : s.rules)
        r.friction.rolling_mu = 0.05;
    for (const std::size_t k : {3u, 50u, 101u}) {
        s.bodies[k].mass = infinite_mass;
        s.bodies[k].v = s.bodies[k].w = Vec3::Zero();
    }
    const Outcome scalar = run(s, "scalar", 1, nullptr, 50);
    REQUIRE(scalar.episodes.size() > 50);
    REQUIRE(scalar.sorts > 2);
    for (const char* kernel : vector_kernels())
        for (int threads : {1, 2})
            for (const char* far : {static_cast<const char*>(nullptr), "0"}) {
                INFO(kernel << ", " << threads << " threads, far bodies from "
                            << (far ? far : "the default"));
                const Outcome v = run(s, kernel, threads, far, 50);
                CHECK(v.state == scalar.state);
                CHECK(v.episodes == scalar.episodes);
            }
}

TEST_CASE("DEMLAB_FRICTION_KERNEL refuses a name it does not know", "[granular][friction]") {
    const EnvOverride use("DEMLAB_FRICTION_KERNEL", "sse9");
    REQUIRE_THROWS_AS(dem::pick_friction_kernel(), InputError);
    REQUIRE_THROWS_WITH(dem::pick_friction_kernel(),
                        Catch::Contains("DEMLAB_FRICTION_KERNEL=sse9") &&
                            Catch::Contains("expected scalar, avx2, avx512 or auto"));
}

TEST_CASE("DEMLAB_FRICTION_FAR_BODIES takes a count and refuses anything else",
          "[granular][friction]") {
    {
        const EnvOverride use("DEMLAB_FRICTION_FAR_BODIES", "12");
        CHECK(dem::pick_friction_far_bodies() == 12);
    }
    CHECK(dem::pick_friction_far_bodies() == dem::friction_far_bodies);
    for (const char* bad : {"-1", "1e5", "many", "99999999999"}) {
        INFO(bad);
        const EnvOverride use("DEMLAB_FRICTION_FAR_BODIES", bad);
        REQUIRE_THROWS_AS(dem::pick_friction_far_bodies(), InputError);
        REQUIRE_THROWS_WITH(dem::pick_friction_far_bodies(),
                            Catch::Contains(std::string("DEMLAB_FRICTION_FAR_BODIES=") + bad) &&
                                Catch::Contains("an integer >= 0"));
    }
}
