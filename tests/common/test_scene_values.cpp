// Single scene values (common/scene_values.cpp and the reader's checks):
// integers at the edge of what a double holds, subnormal and huge numbers,
// values the reader derives (masses, effective mass and radius, unit
// normals), how a value is shown in a message, and safe scene names. Whole
// invalid files are in tests/data/invalid/ (tests/cli/test_scene_cli.cpp).
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fmt/core.h>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

using namespace demlab;

namespace {
using demlab::test::message_of;

// A 2-D scene of a ball above a floor; `scene` and `body` are extra lines
// for those tables (radius = 0.1 unless `body` gives one), `normal` the
// wall's normal.
std::string scene_text(const std::string& scene = "", const std::string& body = "mass = 1.0",
                       const std::string& normal = "[0.0, 1.0]") {
    return fmt::format(
        R"([scene]
dimension = 2
end_time = 1.0
sample_interval = 0.01
{}

[[body]]
id = "A"
position = [0.0, 1.0]
{}

[[wall]]
id = "floor"
point = [0.0, 0.0]
normal = {}

[[contact]]
pair = ["A", "floor"]
law = "hertz"
k = 1e5
)",
        scene, body.find("radius") == std::string::npos ? body + "\nradius = 0.1" : body, normal);
}
} // namespace

TEST_CASE("integers up to 2^53 are read exactly, beyond it they are refused") {
    CHECK(parse_scene(scene_text("", "mass = 9007199254740992"), "m.toml").bodies[0].mass ==
          9007199254740992.0);
    Scene s = parse_scene(scene_text("", "mass = 1\nvelocity = [-9007199254740992, 3]"), "m.toml");
    CHECK(s.bodies[0].v == Vec3(-9007199254740992.0, 3, 0));
    // 2^53 + 1 has no double: toml++ gives no value<double>() and it was
    // unwrapped (undefined behaviour) before
    for (const char* body : {"mass = 9007199254740993", "mass = 9223372036854775807",
                             "mass = 1\nvelocity = [0, -9223372036854775808]",
                             "mass = 1\nvelocity = [10000000000000000, 0]"}) {
        CAPTURE(body);
        std::string m = message_of(scene_text("", body));
        CHECK(m.find("exactly representable as a double") != std::string::npos);
        CHECK((m.find("key 'mass'") != std::string::npos ||
               m.find("key 'velocity'") != std::string::npos));
    }
    // the same number written as a float is fine
    CHECK(parse_scene(scene_text("", "mass = 1\nvelocity = [1e16, 0]"), "m.toml").bodies[0].v[0] ==
          1e16);
}

TEST_CASE("numbers that must be > 0 must be normal doubles") {
    const double tiny = std::numeric_limits<double>::min();
    CHECK(parse_scene(scene_text("", fmt::format("mass = {}", tiny)), "m.toml").bodies[0].mass ==
          tiny);
    for (const char* body : {"mass = 1e-310", "mass = 5e-324"}) {
        std::string m = message_of(scene_text("", body));
        CHECK(m.find("key 'mass'") != std::string::npos);
        CHECK(m.find("subnormal") != std::string::npos);
    }
    std::string text = scene_text();
    text.replace(text.find("end_time = 1.0"), 14, "end_time = 1e-320");
    CHECK(message_of(text).find("[scene]: key 'end_time'") != std::string::npos);
    CHECK(message_of(text).find("subnormal") != std::string::npos);
}

TEST_CASE("a mass from density x volume must be a finite normal double") {
    // in range: the reader's formula
    Scene s = parse_scene(scene_text("", "density = 1e300\nradius = 0.01"), "m.toml");
    CHECK(s.bodies[0].mass == Approx(1e300 * 4.0 / 3.0 * std::numbers::pi * 1e-6));
    struct Case {
        const char* body;
        const char* value;
    };
    for (const Case& c : {Case{"density = 1e308\nradius = 0.5", "of inf kg"},
                          Case{"density = 1e-300\nradius = 1e-5", "of 4.18879"},
                          Case{"density = 1e-300\nradius = 1e-9", "of 0 kg"}}) {
        CAPTURE(c.body);
        std::string m = message_of(scene_text("", c.body));
        CHECK(m.find("key 'density'") != std::string::npos);
        CHECK(m.find("radius") != std::string::npos);
        CHECK(m.find(c.value) != std::string::npos);
    }
}

TEST_CASE("effective mass and radius do not overflow for huge bodies") {
    // m1 m2 = 1e600 overflows; the effective mass is 5e299
    Scene s = parse_scene(R"([scene]
dimension = 2
end_time = 1.0
sample_interval = 0.01

[[body]]
id = "A"
mass = 1e300
radius = 1e200
position = [0.0, 0.0]

[[body]]
id = "B"
mass = 1e300
radius = 1e200
position = [0.0, 1e201]

[[contact]]
pair = ["A", "B"]
law = "linear"
k = 1
)",
                          "huge.toml");
    REQUIRE(s.contacts.size() == 1);
    CHECK(s.contacts[0].m_eff == Approx(5e299));
    CHECK(s.contacts[0].r_eff == Approx(5e199));
}

TEST_CASE("a tiny or huge wall normal is normalised; only all zeros is refused") {
    struct Case {
        const char* normal;
        Vec3 unit;
    };
    const double h = std::sqrt(0.5);
    for (const Case& c :
         {Case{"[0.0, 1e-300]", Vec3(0, 1, 0)}, Case{"[5e-324, 0.0]", Vec3(1, 0, 0)},
          Case{"[1e-300, 1e-300]", Vec3(h, h, 0)}, Case{"[1e300, 1e300]", Vec3(h, h, 0)},
          Case{"[-1.7e308, 1.7e308]", Vec3(-h, h, 0)}}) {
        CAPTURE(c.normal);
        Vec3 n = parse_scene(scene_text("", "mass = 1", c.normal), "n.toml").walls[0].normal;
        CHECK(n.allFinite());
        CHECK((n - c.unit).norm() < 1e-15);
    }
    std::string m = message_of(scene_text("", "mass = 1", "[0.0, -0.0]"));
    CHECK(m.find("key 'normal'") != std::string::npos);
    CHECK(m.find("all components 0") != std::string::npos);
}

TEST_CASE("a message shows each kind of value as what it is") {
    // dimension must be the integer 2 or 3; each wrong value is shown by kind
    struct Case {
        const char* value;
        const char* shown;
    };
    for (const Case& c :
         {Case{"2.0", "got the float 2.0"}, Case{"-3.0", "got the float -3.0"},
          Case{"2.5", "got the float 2.5"}, Case{"1e16", "got the float 1e+16"},
          Case{"inf", "got the float inf"}, Case{"-inf", "got the float -inf"},
          Case{"nan", "got the float nan"}, Case{"4", "got the integer 4"},
          Case{"\"2\"", "got the string \"2\""},
          Case{"\"a\\\"b\\n\"", "got the string \"a\\\"b\\u000A\""},
          Case{"true", "got the boolean true"}, Case{"[2]", "got an array of 1 element(s)"},
          Case{"{ x = 2 }", "got a table"}, Case{"1979-05-27", "got a date/time"}}) {
        CAPTURE(c.value);
        std::string m = message_of(fmt::format(
            "[scene]\ndimension = {}\nend_time = 1.0\nsample_interval = 0.1\n", c.value));
        CHECK(m.find("key 'dimension': expected the integer 2 or 3, " + std::string(c.shown)) !=
              std::string::npos);
    }
}

TEST_CASE("a pair says which element is not an id") {
    struct Case {
        const char* pair;
        const char* fragment;
    };
    for (const Case& c :
         {Case{"[1, 2]", "element 1 is the integer 1"},
          Case{"[\"A\", 2.0]", "element 2 is the float 2.0"},
          Case{"[\"A\", [\"floor\"]]", "element 2 is an array of 1 element(s)"},
          Case{"[\"A\"]", "got an array of 1 element(s)"}, Case{"\"A\"", "got the string \"A\""}}) {
        CAPTURE(c.pair);
        std::string text = scene_text();
        text.replace(text.find("[\"A\", \"floor\"]"), 14, c.pair);
        std::string m = message_of(text);
        CHECK(m.find("key 'pair'") != std::string::npos);
        CHECK(m.find("expected an array of two ids") != std::string::npos);
        CHECK(m.find(c.fragment) != std::string::npos);
    }
}

TEST_CASE("a contact message names only bodies and walls of the scene") {
    // an unknown id: the contact is #1, the id is called unknown
    std::string text = scene_text();
    text.replace(text.find("[\"A\", \"floor\"]"), 14, "[\"A\", \"flor\"]");
    std::string m = message_of(text);
    CHECK(m.find("[[contact]] #1: key 'pair': unknown id \"flor\"") != std::string::npos);
    CHECK(m.find("A-flor") == std::string::npos);
    // another error in a contact with unknown ids
    text.replace(text.find("law = \"hertz\""), 13, "law = \"hertz\"\nalpha = 2");
    m = message_of(text);
    CHECK(m.find("[[contact]] #1: unknown key 'alpha'") != std::string::npos);
    CHECK(m.find("flor") == std::string::npos);
    // known ids: named as the pair
    std::string known = scene_text();
    known.replace(known.find("k = 1e5"), 7, "k = 0");
    CHECK(message_of(known).find("[[contact]] A-floor: key 'k'") != std::string::npos);
}

TEST_CASE("a scene name must be one safe path component") {
    for (const char* name : {"../../escaped", "..", ".", ".hidden", "a/b", "a\\\\b", "x\\u0000y",
                             "a\\nb", "a b", "", "caf\\u00e9", "\\u007f"}) {
        CAPTURE(name);
        std::string m = message_of(scene_text(fmt::format("name = \"{}\"", name)));
        CHECK(m.starts_with("mem.toml:5: [scene]: key 'name': expected a name of 1 to 100"));
        CHECK(m.find("not starting with '.'") != std::string::npos);
    }
    CHECK(message_of(scene_text(fmt::format("name = \"{}\"", std::string(101, 'a'))))
              .find("key 'name'") != std::string::npos);
    for (std::string ok :
         {std::string("zhang_whiten-1.v2"), std::string(100, 'a'), std::string("a..b")})
        CHECK(parse_scene(scene_text(fmt::format("name = \"{}\"", ok)), "m.toml").name == ok);
}

TEST_CASE("the default name, from the file stem, is made safe") {
    struct Case {
        std::string source, name;
    };
    for (const Case& c :
         {Case{"dir/my scene.toml", "my_scene"}, Case{"../.hidden.toml", "_hidden"},
          Case{"x/caf\xc3\xa9.toml", "caf__"}, Case{"a\nb.toml", "a_b"}, Case{".toml", "_toml"},
          Case{"d/" + std::string(150, 'z') + ".toml", std::string(100, 'z')},
          Case{"ok-name_1.toml", "ok-name_1"}}) {
        CAPTURE(c.source);
        CHECK(parse_scene(scene_text(), c.source).name == c.name);
    }
}
