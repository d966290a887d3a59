// Many-body scene keys (design.md, "Many bodies"): box and periodic axes,
// [[fill]] blocks read back key by key, groups, both detected rule kinds,
// 2-D, and the errors that need more than one file to show (each error's
// own file is in tests/data/invalid/, run by tests/cli/test_scene_cli.cpp).
#include "common/errors.hpp"
#include "common/fill.hpp"
#include "common/scene.hpp"
#include "common/scene_detail.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>

using namespace demlab;
using demlab::test::message_of;
using demlab::test::source_path;

namespace {

const std::string header3 = R"(
[scene]
dimension = 3
end_time = 1.0
sample_interval = 0.1
gravity = [0.0, 0.0, -9.81]
box = { min = [0.0, 0.0, 0.0], max = [0.02, 0.03, 0.04] }
periodic = [true, false, false]
)";

const std::string fill_lattice = R"(
[[fill]]
prefix = "p"
count = 12
region = { min = [0.0, 0.0, 0.01], max = [0.02, 0.03, 0.03] }
arrangement = "lattice"
radius = 0.001
density = 2000.0
velocity = [0.1, 0.2, -0.3]
velocity_spread = 0.05
seed = 3
group = "grains"
)";

const std::string floor_wall = R"(
[[wall]]
id = "floor"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
)";

const std::string pairs_rule = R"(
[[contact]]
rule = "all-body-pairs"
law = "tsuji"
k = 1e6
a = 0.07
)";

// The 1-based line of the first `part` in `text`.
int line_of(const std::string& text, const std::string& part) {
    const auto at = text.find(part);
    return 1 +
           static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

bool has(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

} // namespace

TEST_CASE("a fill block is read back key by key through fill_bodies") {
    Scene s = parse_scene(header3 + fill_lattice + floor_wall + pairs_rule, "mem.toml");
    REQUIRE(s.box);
    CHECK(s.box->min == Vec3(0, 0, 0));
    CHECK(s.box->max == Vec3(0.02, 0.03, 0.04));
    CHECK(s.box->periodic == std::array<bool, 3>{true, false, false});
    CHECK(s.detected);
    CHECK(s.contacts.empty());
    REQUIRE(s.groups == std::vector<std::string>{"grains"});

    FillSpec f;
    f.prefix = "p";
    f.count = 12;
    f.region_min = {0, 0, 0.01};
    f.region_max = {0.02, 0.03, 0.03};
    f.arrangement = Arrangement::lattice;
    f.radius_min = f.radius_max = 0.001;
    f.density = 2000;
    f.velocity = {0.1, 0.2, -0.3};
    f.velocity_spread = 0.05;
    f.seed = 3;
    const std::vector<Body> want = fill_bodies(f);
    REQUIRE(s.bodies.size() == want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        CHECK(s.bodies[i].id == want[i].id);
        CHECK(s.bodies[i].x == want[i].x);
        CHECK(s.bodies[i].v == want[i].v);
        CHECK(s.bodies[i].radius == want[i].radius);
        CHECK(s.bodies[i].mass == want[i].mass);
        CHECK(s.bodies[i].group == 0);
    }
    // the seed is used: another one gives other velocities
    f.seed = 4;
    CHECK(fill_bodies(f)[0].v != s.bodies[0].v);
}

TEST_CASE("random fill with a radius range and the box as default region") {
    Scene s = parse_scene(header3 + R"(
[[fill]]
prefix = "q"
count = 50
arrangement = "random"
radius = { min = 0.0008, max = 0.0012 }
density = 2500.0
)" + floor_wall + pairs_rule,
                          "mem.toml");
    REQUIRE(s.bodies.size() == 50);
    double lo = 1, hi = 0;
    for (const Body& b : s.bodies) {
        lo = std::min(lo, b.radius), hi = std::max(hi, b.radius);
        CHECK(b.group == -1);
        CHECK(b.v == Vec3::Zero());
        for (int a = 0; a < 3; ++a) {
            CHECK(b.x[a] - b.radius >= s.box->min[a]);
            CHECK(b.x[a] + b.radius <= s.box->max[a]);
        }
    }
    CHECK(lo >= 0.0008);
    CHECK(hi <= 0.0012);
    CHECK(hi - lo > 0.0002); // a range, not one radius
    CHECK(s.groups.empty());
}

TEST_CASE("detected rules: groups, both kinds, where, tsuji restitution target") {
    const std::string text = header3 + fill_lattice + R"(
[[fill]]
prefix = "b"
count = 4
region = { min = [0.0, 0.0, 0.032], max = [0.02, 0.03, 0.04] }
radius = 0.002
density = 1000.0
group = "beads"

[[body]]
id = "probe"
group = "beads"
mass = 0.01
radius = 0.001
position = [0.01, 0.015, 0.005]
)" + floor_wall + R"(
[[contact]]
rule = "all-body-pairs"
groups = ["grains"]
law = "tsuji"
k = 1e6
restitution = 0.8

[[contact]]
rule = "all-body-pairs"
groups = ["grains", "beads"]
law = "hertz"
k = 2e6

[[contact]]
rule = "all-body-pairs"
groups = ["beads", "beads"]
law = "linear"
k = 1e3
c = 0.1
end = "force"

[[contact]]
rule = "bodies-with-wall"
wall = "floor"
law = "tsuji"
k = 3e6
a = 0.1
)";
    Scene s = parse_scene(text, "bed.toml");
    // [[body]] tables come first (groups in order of first use), then the fills in order
    REQUIRE(s.groups == std::vector<std::string>{"beads", "grains"});
    REQUIRE(s.bodies.size() == 17);
    CHECK(s.bodies[0].id == "probe");
    CHECK(s.bodies[0].group == 0);
    CHECK(s.bodies[1].id == "p0");
    CHECK(s.bodies[1].group == 1);
    CHECK(s.bodies[13].id == "b0");
    CHECK(s.bodies[13].group == 0);
    REQUIRE(s.rules.size() == 4);
    using K = ContactRule::Kind;
    CHECK(s.rules[0].kind == K::body_pairs);
    CHECK(s.rules[0].group_a == 1);
    CHECK(s.rules[0].group_b == 1);
    CHECK(s.rules[0].target_restitution == 0.8);
    CHECK(std::holds_alternative<Tsuji>(s.rules[0].law));
    CHECK(s.rules[0].where == fmt::format("bed.toml:{}: [[contact]] rule \"all-body-pairs\"",
                                          line_of(text, "[[contact]]")));
    CHECK(s.rules[1].group_a == 1);
    CHECK(s.rules[1].group_b == 0);
    CHECK(std::get<Hertz>(s.rules[1].law).k == 2e6);
    CHECK(s.rules[1].covers(0, 1));
    CHECK(!s.rules[1].covers(1, 1));
    CHECK(end_rule(s.rules[2].law) == EndRule::force);
    CHECK(s.rules[2].group_a == 0);
    CHECK(s.rules[2].group_b == 0);
    CHECK(s.rules[3].kind == K::bodies_with_wall);
    CHECK(s.rules[3].wall == 0);
    CHECK(s.rules[3].group_a == -1);
    CHECK(std::get<Tsuji>(s.rules[3].law).a == 0.1);
    CHECK(s.contacts.empty());
}

TEST_CASE("a 2-D fill: two-component box, region, velocity and periodic") {
    Scene s = parse_scene(R"(
[scene]
dimension = 2
end_time = 1.0
sample_interval = 0.1
box = { min = [0.0, 0.0], max = [0.1, 0.05] }
periodic = [true, true]

[[fill]]
prefix = "d"
count = 30
arrangement = "random"
radius = 0.002
density = 1000.0
velocity = [1.0, -1.0]
velocity_spread = 0.5
)" + pairs_rule,
                          "mem.toml");
    CHECK(s.dimension == 2);
    CHECK(s.box->periodic == std::array<bool, 3>{true, true, false});
    REQUIRE(s.bodies.size() == 30);
    for (const Body& b : s.bodies) {
        CHECK(b.x[2] == 0);
        CHECK(b.v[2] == 0);
        CHECK(std::abs(b.v[0] - 1) <= 0.5);
    }
    CHECK(has(message_of(R"(
[scene]
dimension = 2
end_time = 1.0
sample_interval = 0.1
box = { min = [0.0, 0.0, 0.0], max = [0.1, 0.05, 0.1] }
)"),
              "an array of 2 finite numbers"));
}

TEST_CASE("groups on [[body]] restrict the expanded rules of a scene without fill") {
    const std::string scene = R"(
[scene]
dimension = 2
end_time = 1.0
sample_interval = 0.1

[[body]]
id = "A"
group = "g"
mass = 1.0
radius = 0.1
position = [0.0, 0.0]

[[body]]
id = "B"
group = "g"
mass = 1.0
radius = 0.1
position = [1.0, 0.0]

[[body]]
id = "C"
mass = 1.0
radius = 0.1
position = [2.0, 0.0]

[[contact]]
rule = "all-body-pairs"
groups = ["g"]
law = "hertz"
k = 1e5
)";
    Scene s = parse_scene(scene, "mem.toml");
    CHECK(!s.detected);
    CHECK(s.rules.empty());
    REQUIRE(s.contacts.size() == 1);
    CHECK(s.pair_name(s.contacts[0].key()) == "A-B");
    std::string other = scene;
    other.replace(other.find("groups = [\"g\"]"), 14, "groups = [\"h\"]");
    CHECK(has(message_of(other), "unknown group \"h\""));
}

TEST_CASE("detected scenes: the errors beyond the invalid files") {
    // an id of a fill colliding with another fill's
    CHECK(has(message_of(header3 + fill_lattice + R"(
[[fill]]
prefix = "p1"
count = 1
region = { min = [0.0, 0.0, 0.0], max = [0.02, 0.03, 0.005] }
radius = 0.001
density = 2000.0
)"),
              "duplicate id \"p10\" (first used on line"));
    // a body_pairs rule restricted to a group it does not know
    CHECK(has(message_of(header3 + fill_lattice + R"(
[[contact]]
rule = "all-body-pairs"
groups = ["grain"]
law = "hertz"
k = 1e6
)"),
              "unknown group \"grain\"; did you mean \"grains\"?"));
    // a bodies-with-wall rule naming a body
    CHECK(has(message_of(header3 + fill_lattice + R"(
[[contact]]
rule = "bodies-with-wall"
wall = "p3"
law = "hertz"
k = 1e6
)"),
              "a body, not a wall, \"p3\""));
    // an overlap between a hand-written body and a fill, across the periodic x face
    const std::string overlap = header3 + fill_lattice + R"(
[[body]]
id = "X"
mass = 1.0
radius = 0.001
position = [0.0195, 0.001, 0.011]
)";
    const std::string m = message_of(overlap);
    CHECK(has(m, fmt::format(":{}: [[fill]] prefix = \"p\": key 'position': body \"p0\" overlaps "
                             "body \"X\" ([[body]] \"X\", line {}) by 0.0005 m",
                             line_of(overlap, "[[fill]]"), line_of(overlap, "[[body]]"))));
    CHECK(has(m, "no [[contact]] rule covers"));
    CHECK(message_of(overlap + pairs_rule).empty()); // covered: allowed as for declared pairs
    // the same pair from two rules, one unrestricted
    CHECK(has(message_of(header3 + fill_lattice + pairs_rule + R"(
[[contact]]
rule = "all-body-pairs"
groups = ["grains"]
law = "hertz"
k = 1e6
)"),
              "covers pairs of group \"grains\" with group \"grains\", which the rule on line"));
}

TEST_CASE("the bundled many-body scenes read with their counts") {
    Scene bed = read_scene(source_path("data/scenes/settled_bed.toml"));
    CHECK(bed.bodies.size() == 10000);
    CHECK(bed.detected);
    CHECK(bed.box->periodic == std::array<bool, 3>{true, true, false});
    CHECK(bed.rules.size() == 2);
    Scene gas = read_scene(source_path("data/scenes/granular_gas.toml"));
    CHECK(gas.bodies.size() == 3000);
    CHECK(gas.box->periodic == std::array<bool, 3>{true, true, true});
    CHECK(gas.gravity == Vec3::Zero());
    CHECK(gas.walls.empty());
    double volume = 0;
    for (const Body& b : gas.bodies)
        volume += 4.0 / 3.0 * std::numbers::pi * std::pow(b.radius, 3);
    const Vec3 len = gas.box->max - gas.box->min;
    const double phi = volume / (len[0] * len[1] * len[2]);
    CHECK(phi > 0.1);
    CHECK(phi < 0.2);
}

TEST_CASE("a fill's memory is estimated against the given budget before placing") {
    const std::string text = header3 + fill_lattice;
    CHECK_NOTHROW(parse_scene(text, "mem.toml"));
    // 12 bodies of ~500 bytes: refused under a 1 kB budget, with the estimate
    double per_body = 0;
    try {
        parse_scene(text, "mem.toml", 1000);
        FAIL("accepted");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK(has(m, fmt::format("mem.toml:{}: [[fill]] prefix = \"p\": key 'count'",
                                 line_of(text, "count"))));
        CHECK(has(m, "12 bodies need an estimated"));
        CHECK(has(m, "more than the memory budget of 1e-06 GB (given)"));
        const auto at = m.find("(about ");
        REQUIRE(at != std::string::npos);
        per_body = std::stod(m.substr(at + 7));
    }
    CHECK(per_body > 100);
    CHECK(per_body < 1000);
    // the bodies before a block count too
    const std::string two = text + R"(
[[fill]]
prefix = "q"
count = 1
region = { min = [0.0, 0.0, 0.035], max = [0.02, 0.03, 0.04] }
radius = 0.001
density = 2000.0
)";
    CHECK(message_of(two).empty()); // accepted with the default budget
    CHECK_NOTHROW(parse_scene(text, "mem.toml", 12.5 * per_body));
    try {
        parse_scene(two, "mem.toml", 12.5 * per_body); // holds the first block, not both
        FAIL("accepted");
    } catch (const InputError& e) {
        CHECK(has(e.what(), "1 bodies (and the 12 before this block) need an estimated"));
    }
}

TEST_CASE("the overlap grid finds exactly the overlapping pairs, through periodic faces") {
    // random bodies (overlapping freely) against all pairs by nearest image,
    // in boxes of 1, 2 and many cells per axis, 2-D and 3-D
    std::mt19937_64 rng(5);
    auto draw = [&] { return unit_draw(rng()); };
    for (int dim : {2, 3})
        for (double side : {0.004, 0.006, 0.05})
            for (int periodic_mask : {0, 1, 3, 7}) {
                Scene s;
                s.dimension = dim;
                Box box;
                box.max = Vec3(side, side * 1.3, dim == 3 ? side * 0.9 : 0.0);
                for (int a = 0; a < dim; ++a)
                    box.periodic[static_cast<std::size_t>(a)] = (periodic_mask >> a) & 1;
                s.box = box;
                for (int i = 0; i < 300; ++i) {
                    Body b;
                    b.radius = 0.0002 + 0.0008 * draw();
                    b.mass = 1;
                    for (int a = 0; a < dim; ++a)
                        b.x[a] = box.max[a] * draw();
                    s.bodies.push_back(b);
                }
                std::set<std::pair<std::size_t, std::size_t>> grid, brute;
                scene_detail::for_each_overlap(s, [&](std::size_t i, std::size_t j, double x) {
                    CHECK(j < i);
                    CHECK(x > 0);
                    grid.emplace(j, i);
                });
                const Vec3 len = box.max - box.min;
                for (std::size_t i = 0; i < s.bodies.size(); ++i)
                    for (std::size_t j = i + 1; j < s.bodies.size(); ++j) {
                        Vec3 d = s.bodies[j].x - s.bodies[i].x;
                        for (int a = 0; a < dim; ++a)
                            if (box.periodic[static_cast<std::size_t>(a)])
                                d[a] -= len[a] * std::round(d[a] / len[a]);
                        if (d.norm() < s.bodies[i].radius + s.bodies[j].radius) brute.emplace(i, j);
                    }
                CAPTURE(dim, side, periodic_mask);
                CHECK(brute.size() > 0);
                CHECK(grid == brute);
            }
}
