// Scene reading (common/scene.hpp): the bundled scenes with their values,
// rules, defaults and the hash. Invalid files are tested through the
// command line in tests/cli/test_scene_cli.cpp.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <fstream>
#include <numbers>
#include <sstream>

using namespace demlab;
using demlab::test::source_path;
constexpr double pi = std::numbers::pi;

namespace {
std::string file_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}
using demlab::test::message_of;
const std::string header = R"(
[scene]
dimension = 2
end_time = 1.0
sample_interval = 0.01
)";
} // namespace

TEST_CASE("zhang_whiten_1 loads with the paper's values") {
    Scene s = read_scene(source_path("data/scenes/zhang_whiten_1.toml"));
    CHECK(s.name == "zhang_whiten_1");
    CHECK(s.dimension == 2);
    CHECK(s.end_time == 8.0);
    CHECK(s.sample_dt == 0.01);
    CHECK(s.gravity == Vec3(0, -9.8, 0));
    REQUIRE(s.bodies.size() == 1);
    CHECK(s.bodies[0].mass == 40);
    CHECK(s.bodies[0].radius == 1);
    CHECK(s.bodies[0].x == Vec3(20.9, 9.5, 0));
    CHECK(s.bodies[0].v == Vec3(0, -1, 0));
    REQUIRE(s.walls.size() == 1);
    CHECK(s.walls[0].normal == Vec3::UnitY());
    CHECK(s.walls[0].half_width == 15);
    REQUIRE(s.contacts.size() == 1);
    const Contact& c = s.contacts[0];
    CHECK(c.b_is_wall);
    CHECK(s.id_b(c) == "B");
    CHECK(c.m_eff == 40);
    CHECK(c.r_eff == 1);
    REQUIRE(std::holds_alternative<Tsuji>(c.law));
    CHECK(std::get<Tsuji>(c.law).k == 2000);
    CHECK(std::get<Tsuji>(c.law).a == 0.4);
    CHECK(end_rule(c.law) == EndRule::overlap);
    CHECK_FALSE(c.target_restitution);
}

TEST_CASE("zhang_whiten_2 loads with effective masses of both pairs") {
    Scene s = read_scene(source_path("data/scenes/zhang_whiten_2.toml"));
    REQUIRE(s.bodies.size() == 2);
    REQUIRE(s.contacts.size() == 2);
    const Contact& ab = s.contacts[0];
    const Contact& bc = s.contacts[1];
    CHECK(s.bodies[ab.a].id == "A");
    CHECK(s.id_b(ab) == "B");
    CHECK_FALSE(ab.b_is_wall);
    CHECK(ab.m_eff == Approx(4.0 * 40.0 / 44.0));
    CHECK(ab.r_eff == Approx(0.1 * 0.5 / 0.6));
    CHECK(std::get<Tsuji>(ab.law).a == 0.9);
    CHECK(s.id_b(bc) == "C");
    CHECK(bc.m_eff == 40);
    CHECK(bc.r_eff == 0.5);
    CHECK(std::get<Tsuji>(bc.law).k == 50000);
    CHECK(std::get<Tsuji>(bc.law).a == 0.4);
    CHECK(s.bodies[1].v == Vec3(0, -25, 0));
}

TEST_CASE("danby scenes: density gives the mass, q is immovable, end time is p's return") {
    Scene el = read_scene(source_path("data/scenes/danby_elastic.toml"));
    Scene da = read_scene(source_path("data/scenes/danby_damped.toml"));
    const double m = 1000 * 4.0 / 3.0 * pi * 1e-6;
    for (const Scene* s : {&el, &da}) {
        REQUIRE(s->bodies.size() == 2);
        CHECK(s->dimension == 3);
        CHECK(s->bodies[0].mass == Approx(m).epsilon(1e-14));
        CHECK(s->bodies[1].fixed());
        CHECK(s->bodies[0].v == Vec3(4, 0, 0));
        REQUIRE(s->contacts.size() == 1);
        CHECK(s->contacts[0].m_eff == Approx(m).epsilon(1e-14));
        CHECK(s->contacts[0].r_eff == Approx(0.01 * 0.1 / 0.11));
        // the surfaces start 0.4 mm apart
        double gap = (s->bodies[1].x - s->bodies[0].x).norm() - 0.11;
        CHECK(gap == Approx(4e-4).epsilon(1e-9));
    }
    REQUIRE(std::holds_alternative<Hertz>(el.contacts[0].law));
    CHECK(law_name(el.contacts[0].law) == "hertz");
    CHECK(std::get<Hertz>(el.contacts[0].law).k == 1e5);
    // elastic: back at the start after impact, contact and return at 4 m/s
    double tc = closed_form::power_collision_time(m, 1e5, 1.5, 4.0);
    CHECK(el.end_time == Approx(2 * 1e-4 + tc).epsilon(1e-11));

    REQUIRE(std::holds_alternative<KuwabaraKono>(da.contacts[0].law));
    CHECK(da.contacts[0].target_restitution == 0.8);
    CHECK(da.contacts[0].calibration_speed == 4.0);
    CHECK(std::get<KuwabaraKono>(da.contacts[0].law).c == 0); // placeholder until calibrated
    // damped: rebound at 3.2 m/s; the contact lasts longer than the elastic one
    double t_contact = da.end_time - 1e-4 - 4e-4 / 3.2;
    CHECK(t_contact > tc);
    CHECK(t_contact < 1.05 * tc);
}

TEST_CASE("scene hash is FNV-1a 64 of the file text") {
    const std::string path = source_path("data/scenes/danby_elastic.toml");
    std::string text = file_text(path);
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char ch : text)
        h = (h ^ ch) * 0x100000001b3ull;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
    CHECK(read_scene(path).hash == hex);
    CHECK(parse_scene(text + " ", path).hash != hex);
}

TEST_CASE("defaults, 2-D vectors, normalised wall normals") {
    Scene s = parse_scene(header + R"(
[[body]]
id = "A"
mass = 2
radius = 0.5
position = [1, 2]

[[body]]
id = "Q"
mass = inf
radius = 1.0
position = [5, 2]

[[wall]]
id = "W"
point = [0, 0]
normal = [0, 3]

[[contact]]
pair = ["W", "A"]
law = "linear"
k = 100
end = "force"
)",
                          "some/dir/my_scene.toml");
    CHECK(s.name == "my_scene");
    CHECK(s.source == "some/dir/my_scene.toml");
    CHECK(s.gravity == Vec3::Zero());
    CHECK(s.bodies[0].x == Vec3(1, 2, 0));
    CHECK(s.bodies[0].v == Vec3::Zero());
    CHECK(s.bodies[1].fixed());
    CHECK(s.walls[0].normal == Vec3::UnitY());
    CHECK(std::isinf(s.walls[0].half_width));
    REQUIRE(s.contacts.size() == 1);
    // written wall-first, stored body-first
    CHECK(s.contacts[0].a == 0);
    CHECK(s.contacts[0].b_is_wall);
    CHECK(std::get<Linear>(s.contacts[0].law).c == 0);
    CHECK(end_rule(s.contacts[0].law) == EndRule::force);
}

TEST_CASE("rules expand to concrete pairs; an explicit pair takes precedence") {
    Scene s = parse_scene(header + R"(
[[body]]
id = "A"
mass = 1
radius = 0.1
position = [0, 1]

[[body]]
id = "B"
mass = 1
radius = 0.1
position = [1, 1]

[[body]]
id = "F1"
fixed = true
radius = 0.1
position = [2, 1]

[[body]]
id = "F2"
fixed = true
radius = 0.1
position = [3, 1]

[[wall]]
id = "floor"
point = [0, 0]
normal = [0, 1]

[[contact]]
rule = "all-body-pairs"
law = "hertz"
k = 1e5

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
law = "tsuji"
k = 1e5
a = 0.2

[[contact]]
pair = ["B", "A"]
law = "linear"
k = 10
)",
                          "rules.toml");
    std::vector<std::string> pairs;
    for (const Contact& c : s.contacts)
        pairs.push_back(s.bodies[c.a].id + "-" + s.id_b(c) + ":" + std::string(law_name(c.law)));
    // all-body-pairs: A-F1, A-F2, B-F1, B-F2 (A-B is explicit, F1-F2 both fixed);
    // bodies-with-wall: the movable A and B only
    CHECK(pairs == std::vector<std::string>{"A-F1:hertz", "A-F2:hertz", "B-F1:hertz", "B-F2:hertz",
                                            "A-floor:tsuji", "B-floor:tsuji", "B-A:linear"});
    const Contact& af1 = s.contacts[0];
    CHECK(af1.m_eff == 1); // against an immovable body: the movable one's mass
    CHECK(af1.r_eff == Approx(0.05));
}

TEST_CASE("errors start with FILE:LINE: and name the key") {
    CHECK(message_of(header + "\n[[body]]\nid = \"A\"\nmass = 1\nradius = -1\nposition = [0, 0]\n")
              .starts_with("mem.toml:10: [[body]] \"A\": key 'radius'"));
    CHECK(message_of("[scene]\ndimension = 2\nend_tme = 1.0\n").find("did you mean 'end_time'?") !=
          std::string::npos);
    CHECK(message_of("[scene]\ndimension = 2\nend_tme = 1.0\n").starts_with("mem.toml:3: "));
    CHECK(message_of(header + "\n[[body]]\nid = \"A\"\nmass = 1\nradius = 1\nposition = [0, 0]\n"
                              "\n[[contact]]\nrule = \"all-body-pairs\"\nlaw = \"hertz\"\nk = 1\n")
              .find("gives no pair") != std::string::npos);
    CHECK(message_of(header).find("no [[body]]") != std::string::npos);
    CHECK_THROWS_AS(read_scene(source_path("data/scenes/no_such_scene.toml")), InputError);
}
