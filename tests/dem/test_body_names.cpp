// The engine's body ids without the scene's body list (dem/body_names.hpp):
// every id comes back exactly, and a run that gives up its scene
// (run_many(Scene&&)) frees the list, runs the same bits and still names
// its bodies in errors.
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "dem/body_names.hpp"
#include "dem/granular.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace demlab;

namespace {

std::vector<Body> named(const std::vector<std::string>& ids) {
    std::vector<Body> b(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
        b[i].id = ids[i];
    return b;
}

// A gas of n spheres at random in a 2 cm box, periodic in x and y.
Scene falling_gas(long long n, double end_time, bool floor_less) {
    FillSpec f;
    f.prefix = "grain";
    f.count = n;
    f.region_min = Vec3::Zero();
    f.region_max = Vec3::Constant(0.02);
    f.arrangement = Arrangement::random;
    f.radius_min = 0.8e-3;
    f.radius_max = 1.2e-3;
    f.density = 2500;
    f.velocity_spread = 0.5;
    f.seed = 3;
    Scene s;
    s.name = "gas";
    s.source = "gas (built in code)";
    s.end_time = end_time;
    s.sample_dt = end_time / 4;
    s.bodies = fill_bodies(f);
    s.box = Box{Vec3::Zero(), Vec3::Constant(0.02), {true, true, !floor_less}};
    s.detected = true;
    if (floor_less) s.gravity = Vec3(0, 0, -9.81);
    ContactRule r;
    r.kind = ContactRule::Kind::body_pairs;
    r.law = Tsuji{.k = 1e6, .a = 0.2};
    r.where = "test rule";
    s.rules.push_back(r);
    return s;
}

} // namespace

TEST_CASE("body names give back every id, in runs or one by one", "[granular][names]") {
    std::vector<std::string> ids;
    for (int k = 0; k < 120; ++k)
        ids.push_back("p" + std::to_string(k));
    for (const char* s : {"ball", "q7", "q8", "q9", "x01", "x1", "10", "11", "p120", "p", "", "q10",
                          "9999999999999999999", "a0", "a0b", "q11"})
        ids.emplace_back(s);
    const std::vector<Body> bodies = named(ids);
    const dem::BodyNames names(bodies);
    REQUIRE(names.size() == ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i)
        CHECK(names[i] == ids[i]);
    // the 120 fill-style ids are one run: far less than a string each
    CHECK(names.bytes() < 40 * sizeof(std::string));
}

TEST_CASE("a run that gives up its scene frees the bodies and runs the same bits",
          "[granular][names]") {
    const Scene s = falling_gas(100, 2e-3, false);
    dem::ManyOptions o;
    o.dt = 2e-6;
    std::vector<double> kept, freed;
    const auto into = [](std::vector<double>& v) {
        return [&v](const dem::ManySample& m) {
            v.insert(v.end(), m.x.begin(), m.x.end());
            v.insert(v.end(), m.vz.begin(), m.vz.end());
            v.push_back(m.energy.kinetic);
        };
    };
    const dem::ManyResult a = dem::run_many(s, o, into(kept));
    Scene own = s;
    const dem::ManyResult b = dem::run_many(std::move(own), o, into(freed));
    CHECK(own.bodies.empty());
    CHECK(own.rules.size() == s.rules.size()); // the rest of the scene stays
    REQUIRE(kept.size() == freed.size());
    CHECK(kept == freed);
    CHECK(a.statistics.episodes == b.statistics.episodes);
}

TEST_CASE("a run without its scene's body list still names the body that fails",
          "[granular][names]") {
    const Scene s = falling_gas(100, 0.05, true); // no floor or lid: the gas leaves along z
    dem::ManyOptions o;
    o.dt = 1e-5;
    std::string kept, freed;
    try {
        dem::run_many(s, o);
    } catch (const NumericalError& e) {
        kept = e.what();
    }
    Scene own = s;
    try {
        dem::run_many(std::move(own), o);
    } catch (const NumericalError& e) {
        freed = e.what();
    }
    CHECK(own.bodies.empty());
    INFO(kept);
    CHECK(kept.find("left the box through its z m") != std::string::npos);
    CHECK(kept.find("body grain") != std::string::npos);
    CHECK(freed == kept);
}
