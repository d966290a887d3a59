// Friction keys, angular velocities and materials read from scene text
// (design.md, "Friction and rotation"): the values land in Contact::friction,
// ContactRule::friction and Body::w, and model = "hertz-mindlin" derives law
// and friction as LIGGGHTS' hertz / tangential history does, checked here
// against LIGGGHTS' own force expressions (normal_model_hertz.h) evaluated
// in the test. Each refused input has its own file in tests/data/invalid/.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/geometry.hpp"
#include "common/scene.hpp"
#include "common/scene_builder.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

using namespace demlab;

namespace {

const std::string header3 = R"(
[scene]
dimension = 3
end_time = 1.0
sample_interval = 0.1
)";

const std::string glass = R"(
[[material]]
id = "glass"
youngs_modulus = 4.8e10
poisson_ratio = 0.2
density = 2800.0
restitution = 0.9
friction = 0.35
rolling_friction = 0.02
)";

const std::string steel = R"(
[[material]]
id = "steel"
youngs_modulus = 2.0e11
poisson_ratio = 0.3
density = 7800.0
restitution = 0.7
friction = 0.2
)";

Scene parse(const std::string& text) {
    return parse_scene(text, "test.toml");
}

// LIGGGHTS' expressions (normal_model_hertz.h, global_properties.h) for
// materials (E1, nu1), (E2, nu2), restitution e, R* and m* at overlap x and
// overlap rate v, written out independently of common/material.hpp.
struct Liggghts {
    double fn_elastic, fn_damping_per_v, kt, gammat;
};
Liggghts liggghts(double E1, double nu1, double E2, double nu2, double e, double R, double m,
                  double x) {
    const double Y = 1 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
    const double G = 1 / (2 * (2 - nu1) * (1 + nu1) / E1 + 2 * (2 - nu2) * (1 + nu2) / E2);
    const double beta =
        std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi);
    const double sqrtval = std::sqrt(R * x);
    const double Sn = 2 * Y * sqrtval, St = 8 * G * sqrtval;
    const double kn = 4.0 / 3.0 * Y * sqrtval;
    const double gamman = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(Sn * m);
    const double gammat = -2 * std::sqrt(5.0 / 6.0) * beta * std::sqrt(St * m);
    return {kn * x, gamman, St, gammat};
}

// The contact's law and friction against LIGGGHTS at a few overlaps.
void check_against_liggghts(const Law& law, const Friction& f, double m, double R, double E1,
                            double nu1, double E2, double nu2, double e) {
    const Tsuji& t = std::get<Tsuji>(law);
    for (double x : {1e-7, 1e-5, 3e-4}) {
        CAPTURE(x);
        const Liggghts L = liggghts(E1, nu1, E2, nu2, e, R, m, x);
        CHECK(t.elastic(x) == Approx(L.fn_elastic).epsilon(1e-12));
        // the dashpot per unit overlap rate: a sqrt(m k) x^0.25
        CHECK(t.force(x, 1.0, m) - t.elastic(x) == Approx(L.fn_damping_per_v).epsilon(1e-12));
        CHECK(f.stiffness(x) == Approx(L.kt).epsilon(1e-12));
        CHECK(f.damping * std::sqrt(m * f.stiffness(x)) == Approx(L.gammat).epsilon(1e-12));
    }
}

} // namespace

TEST_CASE("friction keys of a declared pair land in Contact::friction") {
    const std::string bodies = R"(
[[body]]
id = "A"
mass = 1.0
radius = 0.01
position = [0.0, 0.0, 0.05]
angular_velocity = [1.0, -2.0, 3.5]

[[wall]]
id = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
)";
    SECTION("kt_ratio against a Hertz law: kt = ratio 1.5 k") {
        Scene s = parse(header3 + bodies + R"(
[[contact]]
pair = ["A", "floor"]
law = "hertz"
k = 2.0e6
mu = 0.3
kt_ratio = 0.8
tangential_damping = 0.4
rolling_mu = 0.01
)");
        const Friction& f = s.contacts.at(0).friction;
        CHECK(s.frictional());
        CHECK(f.mu == 0.3);
        CHECK(f.model == Tangential::mindlin);
        CHECK(f.kt_ratio == 0.8);
        CHECK(f.kt == Approx(0.8 * 1.5 * 2.0e6).epsilon(1e-15));
        CHECK(f.damping == 0.4);
        CHECK(f.rolling_mu == 0.01);
        CHECK(s.bodies[0].w == Vec3(1.0, -2.0, 3.5));
        CHECK_FALSE(s.contacts[0].model);
    }
    SECTION("linear tangential against a linear law, kt_ratio of k") {
        Scene s = parse(header3 + bodies + R"(
[[contact]]
pair = ["A", "floor"]
law = "linear"
k = 5.0e4
c = 2.0
mu = 0.5
tangential = "linear"
kt_ratio = 0.25
)");
        const Friction& f = s.contacts.at(0).friction;
        CHECK(f.model == Tangential::linear);
        CHECK(f.kt == 0.25 * 5.0e4);
        CHECK(f.stiffness(1e-3) == f.kt);
        CHECK(f.damping == 0);
    }
    SECTION("kt given: kept as written, kt_ratio NaN") {
        Scene s = parse(header3 + bodies + R"(
[[contact]]
pair = ["A", "floor"]
law = "tsuji"
k = 1.0e6
a = 0.1
mu = 0.3
kt = 7.5e5
)");
        const Friction& f = s.contacts.at(0).friction;
        CHECK(f.kt == 7.5e5);
        CHECK(std::isnan(f.kt_ratio));
        CHECK(f.stiffness(4e-6) == Approx(7.5e5 * 2e-3).epsilon(1e-15));
    }
    SECTION("no mu, or mu = 0 alone: frictionless") {
        for (const char* extra : {"", "mu = 0.0\n"}) {
            Scene s = parse(header3 + bodies +
                            "\n[[contact]]\npair = [\"A\", \"floor\"]\nlaw = \"hertz\"\nk = 1e6\n" +
                            extra);
            CHECK_FALSE(s.frictional());
            CHECK_FALSE(s.contacts.at(0).friction.active());
        }
    }
}

TEST_CASE("friction keys and angular velocity in a many-body scene") {
    Scene s = parse(R"(
[scene]
dimension = 2
end_time = 1.0
sample_interval = 0.1

[[fill]]
prefix = "p"
count = 6
region = { min = [0.0, 0.0], max = [0.02, 0.01] }
radius = 0.001
density = 1000.0
angular_velocity = -4.0

[[body]]
id = "big"
mass = 0.01
radius = 0.002
position = [0.05, 0.05]
angular_velocity = 2.5

[[contact]]
rule = "all-body-pairs"
law = "tsuji"
k = 1e6
a = 0.2
mu = 0.4
kt_ratio = 0.7
)");
    REQUIRE(s.rules.size() == 1);
    const Friction& f = s.rules[0].friction;
    CHECK(s.frictional());
    CHECK(f.mu == 0.4);
    CHECK(f.kt == Approx(0.7 * 1.5e6).epsilon(1e-15));
    CHECK(s.bodies[0].w == Vec3(0, 0, 2.5)); // [[body]] tables come first
    for (std::size_t i = 1; i < s.bodies.size(); ++i)
        CHECK(s.bodies[i].w == Vec3(0, 0, -4.0));
}

TEST_CASE("a body's mass: its own mass or density wins over its material's density") {
    Scene s = parse(header3 + glass + R"(
[[body]]
id = "from_material"
material = "glass"
radius = 0.01
position = [0.0, 0.0, 0.0]

[[body]]
id = "own_density"
material = "glass"
density = 1000.0
radius = 0.01
position = [0.1, 0.0, 0.0]

[[body]]
id = "own_mass"
material = "glass"
mass = 3.0
radius = 0.01
position = [0.2, 0.0, 0.0]
)");
    const double volume = 4.0 / 3.0 * std::numbers::pi * 1e-6;
    CHECK(s.bodies[0].mass == Approx(2800.0 * volume).epsilon(1e-15));
    CHECK(s.bodies[1].mass == Approx(1000.0 * volume).epsilon(1e-15));
    CHECK(s.bodies[2].mass == 3.0);
    for (const Body& b : s.bodies)
        CHECK(b.material == 0);
    REQUIRE(s.materials.size() == 1);
    CHECK(s.materials[0].rolling_friction == 0.02);
}

TEST_CASE("hertz-mindlin on declared pairs matches LIGGGHTS' force expressions") {
    Scene s = parse(header3 + glass + steel + R"(
[[body]]
id = "A"
material = "glass"
radius = 0.01
position = [0.0, 0.0, 0.05]

[[body]]
id = "B"
material = "steel"
radius = 0.004
position = [0.0, 0.0, 0.0641]

[[wall]]
id = "floor"
material = "steel"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[contact]]
pair = ["A", "B"]
model = "hertz-mindlin"

[[contact]]
pair = ["A", "floor"]
model = "hertz-mindlin"
)");
    REQUIRE(s.contacts.size() == 2);
    const double volume = 4.0 / 3.0 * std::numbers::pi;
    const double ma = 2800 * volume * 1e-6, mb = 7800 * volume * 64e-9;
    SECTION("sphere-sphere: R* and m* of the pair; the smaller restitution and friction") {
        const Contact& c = s.contacts[0];
        REQUIRE(c.model);
        CHECK(c.r_eff == Approx(0.01 * 0.004 / 0.014).epsilon(1e-15));
        CHECK(c.m_eff == Approx(ma * mb / (ma + mb)).epsilon(1e-14));
        check_against_liggghts(c.law, c.friction, c.m_eff, c.r_eff, 4.8e10, 0.2, 2.0e11, 0.3, 0.7);
        CHECK(c.friction.mu == 0.2);
        CHECK(c.friction.rolling_mu == 0.0); // steel gives none: the smaller
        CHECK(c.friction.model == Tangential::mindlin);
        // Tsuji's claimed restitution at a = sqrt(5) |beta| is the materials' e.
        CHECK(closed_form::tsuji_restitution_claim(std::get<Tsuji>(c.law).a) ==
              Approx(0.7).epsilon(1e-12));
    }
    SECTION("sphere-wall: R* = R, m* = m") {
        const Contact& c = s.contacts[1];
        CHECK(c.r_eff == 0.01);
        CHECK(c.m_eff == Approx(ma).epsilon(1e-15));
        check_against_liggghts(c.law, c.friction, c.m_eff, c.r_eff, 4.8e10, 0.2, 2.0e11, 0.3, 0.7);
    }
}

TEST_CASE("a [[material_pair]] sets restitution and friction of two materials") {
    Scene s = parse(header3 + glass + steel + R"(
[[material_pair]]
materials = ["steel", "glass"]
restitution = 0.5
friction = 0.6

[[body]]
id = "A"
material = "glass"
radius = 0.01
position = [0.0, 0.0, 0.05]

[[body]]
id = "C"
material = "glass"
radius = 0.01
position = [0.5, 0.0, 0.05]

[[wall]]
id = "floor"
material = "steel"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
model = "hertz-mindlin"

[[contact]]
pair = ["A", "C"]
model = "hertz-mindlin"
)");
    REQUIRE(s.contacts.size() == 3);
    for (const Contact& c : s.contacts) {
        REQUIRE(c.model);
        if (c.b_is_wall) {
            CHECK(c.model->pairing.restitution == 0.5);
            CHECK(c.friction.mu == 0.6);
            CHECK(c.friction.rolling_mu == 0.0); // not given: the smaller of 0.02 and 0
            check_against_liggghts(c.law, c.friction, c.m_eff, c.r_eff, 4.8e10, 0.2, 2.0e11, 0.3,
                                   0.5);
        } else { // glass on glass: glass's own values
            CHECK(c.model->pairing.restitution == 0.9);
            CHECK(c.friction.mu == 0.35);
            CHECK(c.friction.rolling_mu == 0.02);
            check_against_liggghts(c.law, c.friction, c.m_eff, 0.005, 4.8e10, 0.2, 4.8e10, 0.2,
                                   0.9);
        }
    }
}

TEST_CASE("hertz-mindlin on detected rules: one material pair and R* per rule") {
    Scene s = parse(header3 + glass + steel + R"(
[[fill]]
prefix = "g"
count = 8
region = { min = [0.0, 0.0, 0.001], max = [0.01, 0.01, 0.011] }
radius = 0.001
material = "glass"
group = "glass"

[[fill]]
prefix = "s"
count = 8
region = { min = [0.02, 0.0, 0.001], max = [0.03, 0.01, 0.011] }
radius = 0.002
material = "steel"
group = "steel"

[[wall]]
id = "floor"
material = "steel"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[contact]]
rule = "all-body-pairs"
groups = ["glass"]
model = "hertz-mindlin"

[[contact]]
rule = "all-body-pairs"
groups = ["glass", "steel"]
model = "hertz-mindlin"

[[contact]]
rule = "all-body-pairs"
groups = ["steel"]
model = "hertz-mindlin"

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
groups = ["glass"]
model = "hertz-mindlin"
)");
    REQUIRE(s.rules.size() == 4);
    const double volume = 4.0 / 3.0 * std::numbers::pi;
    const double mg = 2800 * volume * 1e-9, ms = 7800 * volume * 8e-9;
    CHECK(s.bodies[0].mass == Approx(mg).epsilon(1e-15)); // density from the material
    CHECK(s.bodies[8].mass == Approx(ms).epsilon(1e-15));
    struct Want {
        double R, m, E2, nu2, e, mu;
    };
    const Want want[] = {
        {0.0005, mg / 2, 4.8e10, 0.2, 0.9, 0.35},
        {0.002 / 3, mg * ms / (mg + ms), 2.0e11, 0.3, 0.7, 0.2},
        {0.001, ms / 2, 2.0e11, 0.3, 0.7, 0.2},
        {0.001, mg, 2.0e11, 0.3, 0.7, 0.2},
    };
    for (std::size_t i = 0; i < 4; ++i) {
        CAPTURE(i);
        const ContactRule& r = s.rules[i];
        REQUIRE(r.model);
        CHECK(r.model->r_eff == Approx(want[i].R).epsilon(1e-15));
        CHECK(r.friction.mu == want[i].mu);
        const double E1 = i == 2 ? 2.0e11 : 4.8e10, nu1 = i == 2 ? 0.3 : 0.2;
        check_against_liggghts(r.law, r.friction, want[i].m, want[i].R, E1, nu1, want[i].E2,
                               want[i].nu2, want[i].e);
    }
}

TEST_CASE("a detected hertz-mindlin rule over several radii or materials varies per pair") {
    // a fill's radius range: per_pair_radius, the law the first pair's
    const Scene poly = parse(header3 + glass + R"(
[[fill]]
prefix = "g"
count = 8
region = { min = [0.0, 0.0, 0.0], max = [0.01, 0.01, 0.01] }
radius = { min = 0.0008, max = 0.0012 }
material = "glass"

[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"
)");
    REQUIRE(poly.rules.size() == 1);
    const ContactRule& r = poly.rules[0];
    CHECK(r.per_pair_radius);
    CHECK(r.pairings.empty());
    // the first body of each side: of an all-body-pairs rule, the first body twice
    CHECK(r.model->r_eff == effective_radius(poly.bodies[0].radius, poly.bodies[0].radius));
    CHECK(poly.per_pair_rule() == &r);
    CHECK(per_pair_refusal(poly, "X").find("X cannot run this rule: it covers bodies of several "
                                           "radii") != std::string::npos);
    // two materials in one group: one pairing per material pair, each as
    // LIGGGHTS derives it; one radius, so not per_pair_radius
    const Scene two = parse(header3 + glass + steel + R"(
[[material_pair]]
materials = ["glass", "steel"]
restitution = 0.6
friction = 0.25

[[fill]]
prefix = "g"
count = 8
region = { min = [0.0, 0.0, 0.0], max = [0.01, 0.01, 0.01] }
radius = 0.001
material = "glass"

[[fill]]
prefix = "s"
count = 8
region = { min = [0.02, 0.0, 0.0], max = [0.03, 0.01, 0.01] }
radius = 0.001
material = "steel"

[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"
)");
    const ContactRule& q = two.rules.at(0);
    CHECK_FALSE(q.per_pair_radius);
    REQUIRE(q.pairings.size() == 3);
    CHECK(two.frictional());
    struct Want {
        double E1, nu1, E2, nu2, e, mu;
    };
    const Want want[] = {{4.8e10, 0.2, 4.8e10, 0.2, 0.9, 0.35},
                         {4.8e10, 0.2, 2.0e11, 0.3, 0.6, 0.25},
                         {2.0e11, 0.3, 2.0e11, 0.3, 0.7, 0.2}};
    for (std::size_t i = 0; i < 3; ++i) {
        CAPTURE(i);
        const HertzMindlin& p = q.pairings[i];
        CHECK(p.r_eff == 0.0005);
        CHECK(p.pairing.friction == want[i].mu);
        check_against_liggghts(p.normal(EndRule::overlap), p.tangential(), 1e-5, 0.0005, want[i].E1,
                               want[i].nu1, want[i].E2, want[i].nu2, want[i].e);
    }
}

TEST_CASE("an expanded hertz-mindlin rule of a listed scene takes each pair's own R*") {
    // Without [[fill]] a rule expands into pairs, each with its own R*, so
    // bodies of different radii are fine.
    Scene s = parse(header3 + glass + R"(
[[body]]
id = "A"
material = "glass"
radius = 0.01
position = [0.0, 0.0, 0.05]

[[body]]
id = "B"
material = "glass"
radius = 0.002
position = [0.1, 0.0, 0.05]

[[body]]
id = "C"
material = "glass"
radius = 0.005
position = [0.2, 0.0, 0.05]

[[contact]]
rule = "all-body-pairs"
model = "hertz-mindlin"
)");
    REQUIRE(s.contacts.size() == 3);
    for (const Contact& c : s.contacts) {
        const double ra = s.bodies[static_cast<std::size_t>(c.a)].radius;
        const double rb = s.bodies[static_cast<std::size_t>(c.b)].radius;
        CHECK(c.model->r_eff == Approx(ra * rb / (ra + rb)).epsilon(1e-15));
        check_against_liggghts(c.law, c.friction, c.m_eff, c.r_eff, 4.8e10, 0.2, 4.8e10, 0.2, 0.9);
    }
}

TEST_CASE("SceneBuilder carries friction and spin, and refuses what the reader refuses") {
    Friction f;
    f.mu = 0.3;
    f.kt = 1e5;
    f.damping = 0.2;
    Scene s = SceneBuilder("spin")
                  .end_time(1)
                  .sample_dt(0.1)
                  .body("A", 1.0, 0.01, Vec3(0, 0.05, 0))
                  .spin(Vec3(0, 0, 2))
                  .wall("floor", Vec3::Zero())
                  .contact("A", "floor", Hertz{1e6})
                  .friction(f)
                  .build();
    CHECK(s.frictional());
    CHECK(s.contacts.at(0).friction.kt == 1e5);
    CHECK(s.bodies[0].w == Vec3(0, 0, 2));
    Friction no_kt;
    no_kt.mu = 0.3;
    Friction rolling;
    rolling.rolling_mu = 0.1;
    for (const Friction& bad : {no_kt, rolling}) {
        SceneBuilder b("bad");
        b.body("A", 1.0, 0.01, Vec3(0, 0.05, 0)).wall("floor", Vec3::Zero());
        b.contact("A", "floor", Hertz{1e6});
        CHECK_THROWS_AS(b.friction(bad), InputError);
    }
    SceneBuilder fixed("fixed");
    fixed.body("F", infinite_mass, 0.01, Vec3::Zero());
    CHECK_THROWS_AS(fixed.spin(Vec3(1, 0, 0)), InputError);
}
