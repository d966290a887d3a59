// Scenes built in code (common/scene_builder.hpp) go through the reader's
// resolution: the same contacts, keys and derived values as the same scene
// written as a file, and the same refusals.
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "common/scene_builder.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace demlab;

namespace {
const std::string file = R"(
[scene]
dimension = 2
end_time = 1.0
sample_interval = 0.01
gravity = [0.0, -9.8]

[[body]]
id = "A"
mass = 4.0
radius = 0.1
position = [0.0, 1.0]
velocity = [0.0, -1.0]

[[body]]
id = "B"
mass = 40.0
radius = 0.5
position = [0.0, 2.0]

[[wall]]
id = "floor"
point = [0.0, 0.0]
normal = [0.0, 1.0]

[[contact]]
pair = ["B", "A"]
law = "linear"
k = 1000.0
c = 2.0

[[contact]]
pair = ["floor", "A"]
law = "linear"
k = 1000.0
c = 2.0
)";

SceneBuilder builder() {
    const Law law = Linear{1000.0, 2.0, EndRule::overlap};
    SceneBuilder b("mem", 2);
    b.end_time(1.0)
        .sample_dt(0.01)
        .gravity(Vec3(0, -9.8, 0))
        .body("A", 4.0, 0.1, Vec3(0, 1, 0), Vec3(0, -1, 0))
        .body("B", 40.0, 0.5, Vec3(0, 2, 0))
        .wall("floor", Vec3::Zero(), Vec3::UnitY())
        .contact("B", "A", law)
        .contact("floor", "A", law);
    return b;
}

// The same pairs, orientations, derived values (bitwise: derived in one
// place), laws and targets.
void check_same_contacts(const Scene& a, const Scene& b) {
    REQUIRE(a.contacts.size() == b.contacts.size());
    for (std::size_t i = 0; i < a.contacts.size(); ++i) {
        const Contact &x = a.contacts[i], &y = b.contacts[i];
        CAPTURE(i);
        CHECK((x.a == y.a && x.b == y.b && x.b_is_wall == y.b_is_wall)); // orientation too
        CHECK(x.m_eff == y.m_eff);
        CHECK(x.r_eff == y.r_eff);
        CHECK(law_name(x.law) == law_name(y.law));
        CHECK(x.target_restitution == y.target_restitution);
        CHECK(x.calibration_speed == y.calibration_speed);
    }
}
} // namespace

TEST_CASE("A built scene resolves its contacts as the reader does", "[scene-builder]") {
    const Scene a = builder().build(), b = parse_scene(file, "mem.toml");
    check_same_contacts(a, b);
    CHECK(a.pair_name(a.contacts[0].key()) == "B-A");
    CHECK(a.pair_name(a.contacts[1].key()) == "A-floor"); // body first against a wall
    CHECK(a.contacts[0].m_eff == Approx(4.0 * 40.0 / 44.0));
    CHECK(a.contacts[1].m_eff == 4.0);
    CHECK(a.source == "mem (built in code)");
}

TEST_CASE("A built fixed body, bounded wall and target restitution match the file's",
          "[scene-builder]") {
    const std::string more = R"(
[[body]]
id = "Q"
fixed = true
radius = 0.3
position = [1.0, 1.0]

[[wall]]
id = "ledge"
point = [0.0, 0.0]
normal = [0.0, 1.0]
half_width = 15.0

[[contact]]
pair = ["A", "Q"]
law = "linear"
k = 1000.0
restitution = 0.5
impact_speed = 2.0
)";
    const Scene a = builder()
                        .body("Q", infinite_mass, 0.3, Vec3(1, 1, 0))
                        .wall("ledge", Vec3::Zero(), Vec3::UnitY(), 15.0)
                        .contact("A", "Q", Linear{1000, 0, EndRule::overlap})
                        .target(0.5, 2.0)
                        .build();
    const Scene b = parse_scene(file + more, "mem.toml");
    check_same_contacts(a, b);
    CHECK(a.bodies[2].fixed());
    CHECK(a.walls[1].half_width == 15.0);
    CHECK(a.contacts[2].m_eff == 4.0); // against a fixed body: the movable one's mass
    CHECK(a.contacts[2].target_restitution == 0.5);
    CHECK(!a.contacts[1].target_restitution);
}

TEST_CASE("A built scene is refused where the file would be", "[scene-builder]") {
    const Law law = Linear{1000.0, 0.0, EndRule::overlap};
    auto base = [] {
        return SceneBuilder("bad", 2)
            .end_time(1)
            .sample_dt(0.1)
            .body("A", 1, 0.1, Vec3(0, 1, 0))
            .body("B", 1, 0.1, Vec3(0, 1.15, 0)); // overlaps A by 0.05
    };
    CHECK_THROWS_WITH(base().build(), Catch::Contains("bad (built in code)") &&
                                          Catch::Contains("overlaps body \"A\""));
    CHECK_NOTHROW(base().contact("A", "B", law).build());
    CHECK_THROWS_WITH(base().contact("A", "B", law).contact("B", "A", law).build(),
                      Catch::Contains("declared twice"));
    CHECK_THROWS_WITH(base().contact("A", "C", law).build(), Catch::Contains("unknown id \"C\""));
    CHECK_THROWS_AS(base().target(0.5), InputError); // no contact yet
}

TEST_CASE("A built scene's bodies and walls are checked as the reader checks them",
          "[scene-builder]") {
    const Law law = Linear{1000.0, 0.0, EndRule::overlap};
    auto ball = [](double mass, double radius, const Vec3& v = Vec3::Zero()) {
        return SceneBuilder("odd", 2).end_time(1).sample_dt(0.1).body("A", mass, radius,
                                                                      Vec3(0, 1, 0), v);
    };
    CHECK_NOTHROW(ball(1, 0.1).build());
    CHECK_THROWS_WITH(ball(0, 0.1).build(),
                      Catch::Contains("odd (built in code)") && Catch::Contains("mass 0"));
    CHECK_THROWS_WITH(ball(1, -0.1).build(), Catch::Contains("radius -0.1"));
    CHECK_THROWS_WITH(ball(infinite_mass, 0.1, Vec3(1, 0, 0)).build(),
                      Catch::Contains("immovable body moves"));
    CHECK_THROWS_WITH(ball(1, 0.1).wall("w", Vec3::Zero(), Vec3::Zero()).build(),
                      Catch::Contains("wall \"w\"") && Catch::Contains("non-zero"));
    CHECK_THROWS_WITH(ball(1, 0.1).wall("w", Vec3::Zero(), Vec3::UnitY(), 0).build(),
                      Catch::Contains("half_width 0"));
    // A normal of any length is stored at unit length, tiny ones too.
    const Scene s =
        ball(1, 0.1).wall("w", Vec3::Zero(), Vec3(0, 1e-300, 0)).contact("A", "w", law).build();
    CHECK(s.walls[0].normal == Vec3::UnitY());
}
