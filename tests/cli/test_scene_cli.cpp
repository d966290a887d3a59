// `demlab scene check` and `demlab laws` through the executable: every
// bundled scene checks out; every invalid file in tests/data/invalid/ exits
// with status 2 and a message naming the file, the line and the key.
#include "support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <set>
#include <string>
#include <unistd.h>
#include <vector>

using demlab::test::run_demlab;
using demlab::test::source_path;

namespace {

struct InvalidCase {
    const char* file; // in tests/data/invalid/, without .toml
    int line;         // the line the message must point to
    std::vector<std::string> fragments;
    std::vector<std::string> absent = {}; // misleading text the message must not contain
};

// One small file per error; the fragments name the key and what was expected.
const std::vector<InvalidCase> invalid_cases = {
    {"unknown_key_typo", 11, {"unknown key 'radus'", "did you mean 'radius'?"}},
    {"wrong_type_mass", 10, {"key 'mass'", "expected a number > 0", "got the string \"1.0\""}},
    {"wrong_type_fixed", 13, {"key 'fixed'", "expected true or false"}},
    {"vector_length", 12, {"key 'position'", "array of 2", "got an array of 3"}},
    {"non_finite_radius", 11, {"key 'radius'", "expected a number > 0 (m)", "got the float inf"}},
    {"nan_velocity", 13, {"key 'velocity'", "element 2 is the float nan", "finite numbers"}},
    {"mass_negative", 10, {"key 'mass'", "> 0 (kg) or inf", "got the float -1.0"}},
    {"radius_zero", 11, {"key 'radius'", "> 0", "got the float 0.0"}},
    {"radius_subnormal",
     11,
     {"key 'radius'", "at least 2.2250738585072014e-308", "subnormal", "got the float 1e-310"}},
    {"stiffness_zero", 22, {"key 'k'", "> 0 (N/m^1.5)", "got the float 0.0"}},
    // numbers that do not convert to a double
    {"integer_beyond_2p53_mass",
     10,
     {"key 'mass'", "exactly representable as a double", "2^53",
      "got the integer 9007199254740993"}},
    {"integer_beyond_2p53_velocity",
     13,
     {"key 'velocity'", "element 2 is the integer -10000000000000000",
      "exactly representable as a double", "e.g. 1e16"}},
    {"integer_min_position",
     12,
     {"key 'position'", "element 1 is the integer -9223372036854775808", "2^53"}},
    {"integer_beyond_2p53_stiffness",
     22,
     {"key 'k'", "exactly representable", "got the integer 10000000000000000"}},
    // derived values
    {"density_overflow",
     10,
     {"[[body]] \"A\"", "key 'density'", "density 1e+308 kg/m^3 and radius 10 m (line 11)",
      "mass 4/3 pi radius^3 density of inf kg", "a finite, normal double"}},
    {"density_underflow",
     10,
     {"key 'density'", "density 1e-300 kg/m^3 and radius 1e-10 m", "of 0 kg"}},
    {"effective_mass_subnormal",
     20,
     {"[[contact]] A-B", "bodies \"A\" (mass 2.3e-308 kg) and \"B\" (mass 2.3e-308 kg)",
      "effective mass a b / (a + b) of 1.15e-308 kg", "a normal double"}},
    {"effective_radius_subnormal",
     20,
     {"[[contact]] A-B", "(radius 3e-308 m)", "effective radius a b / (a + b) of 1.5", "e-308 m"}},
    {"sample_interval_zero", 5, {"[scene]", "key 'sample_interval'", "> 0 (s)"}},
    {"end_time_negative", 4, {"[scene]", "key 'end_time'", "> 0 (s)", "got the float -1.0"}},
    {"restitution_above_one", 23, {"key 'restitution'", "in (0, 1]", "got the float 1.2"}},
    {"restitution_zero", 23, {"key 'restitution'", "in (0, 1]", "got the float 0.0"}},
    {"damping_and_restitution", 24, {"key 'restitution'", "either 'c' (line 23)", "not both"}},
    {"restitution_elastic_law", 23, {"key 'restitution'", "\"hertz\" has no damping parameter"}},
    {"impact_speed_alone", 24, {"key 'impact_speed'", "with 'restitution' only"}},
    {"duplicate_id", 14, {"key 'id'", "duplicate id \"A\"", "first used on line 8"}},
    {"duplicate_wall_id", 14, {"[[wall]] \"A\"", "duplicate id \"A\""}},
    {"duplicate_pair", 25, {"key 'pair'", "A-floor declared twice", "first on line 20"}},
    {"unknown_id_in_pair",
     20,
     {"[[contact]] #1: key 'pair'", "unknown id \"flor\"", "did you mean \"floor\"?"},
     {"A-flor"}},
    {"unknown_law",
     21,
     {"key 'law'", "unknown law \"hretz\"", "did you mean \"hertz\"?",
      "valid laws: linear, hertz, power, tsuji, kuwabara-kono, general"}},
    {"unknown_law_parameter",
     23,
     {"unknown key 'alpha'", "valid keys for law \"hertz\": pair", ", k"}},
    {"unknown_rule", 20, {"key 'rule'", "\"all-body-pairs\" or \"bodies-with-wall\"", "all-pairs"}},
    {"rule_missing_wall", 19, {"missing required key 'wall'", "bodies-with-wall"}},
    {"self_pair", 20, {"key 'pair'", "body \"A\" with itself"}},
    {"immovable_pair", 21, {"[[contact]] A-B", "key 'pair'", "both are immovable"}},
    {"fixed_body_with_wall", 20, {"[[contact]] A-floor", "both are immovable"}},
    {"initial_overlap",
     14,
     {"key 'position'", "overlaps body \"A\" by 0.05 m at t = 0", "no [[contact]]"}},
    {"initial_wall_overlap", 8, {"key 'position'", "overlaps wall \"floor\" by 0.05 m"}},
    {"missing_radius", 8, {"[[body]] \"A\"", "missing required key 'radius'"}},
    {"missing_law_parameter", 19, {"missing required key 'k'", "N/m^1.5"}},
    {"missing_scene", 1, {"missing required table [scene]"}},
    {"mass_and_density", 13, {"key 'density'", "either 'mass' or 'density'"}},
    {"toml_syntax", 9, {"not valid TOML"}},
    {"dimension_four", 3, {"key 'dimension'", "the integer 2 or 3", "got the integer 4"}},
    {"dimension_float",
     3,
     {"key 'dimension'", "expected the integer 2 or 3, got the float 2.0"},
     {"got 2\n"}},
    {"zero_normal", 17, {"[[wall]] \"floor\"", "key 'normal'", "non-zero", "all components 0"}},
    {"pair_of_integers",
     20,
     {"key 'pair'", "element 1 is the integer 1", "an array of two ids"},
     {"got an array of 2 element(s)"}},
    // a message names only bodies and walls of the scene (unknown ids as unknown)
    {"unknown_ids_bad_law", 21, {"[[contact]] #1: key 'law'", "unknown law \"hretz\""}, {"X-Y"}},
    // scene names: one safe path component
    {"name_escape",
     6,
     {"[scene]", "key 'name'", "letters (a-z, A-Z), digits, '_', '-' or '.'",
      "not starting with '.'", "got the string \"../../escaped\""}},
    {"name_nul", 6, {"key 'name'", "got the string \"x\\u0000y\""}},
    // many bodies: box, periodic axes, [[fill]] blocks, detected rules
    {"box_min_not_below_max",
     6,
     {"[scene] box: key 'max'", "expected max > min on axis y", "min = 0 m, max = 0 m"}},
    {"periodic_without_box", 6, {"key 'periodic'", "needs a box"}},
    {"periodic_without_fill",
     7,
     {"key 'periodic'", "need a scene with [[fill]] blocks", "without images"}},
    {"periodic_wrong_length", 7, {"key 'periodic'", "array of 2 booleans", "got an array of 3"}},
    {"periodic_axis_too_short",
     7,
     {"key 'periodic'", "axis y is periodic with length 0.015 m", "two largest diameters",
      "at least 0.02 m"}},
    {"body_outside_box",
     9,
     {"[[body]] \"A\": key 'position'", "outside the box on axis y", "centre 0.095 m",
      "box [0, 0.1] m ([scene] box, line 6)"}},
    {"fill_region_outside_box",
     11,
     {"[[fill]] prefix = \"p\": key 'region'", "on axis y the region [0, 0.2] m",
      "not inside the box [0, 0.1] m"}},
    {"fill_random_too_many",
     7,
     {"[[fill]] prefix = \"p\"", "200 bodies wanted", "random placement fitted 61"}},
    {"fill_lattice_too_many", 7, {"[[fill]] prefix = \"p\"", "101 bodies wanted", "fits 81"}},
    {"fill_memory_budget",
     9,
     {"key 'count'", "1000000000000000 bodies need an estimated", "GB to read",
      "more than the memory budget of", "half of the machine's"}},
    {"fill_count_float", 9, {"key 'count'", "an integer >= 1", "got the float 10000.0"}},
    {"fill_radius_range",
     11,
     {"[[fill]] prefix = \"p\" radius: key 'max'", "max >= min = 0.005 m", "got 0.004 m"}},
    {"fill_unknown_arrangement",
     12,
     {"key 'arrangement'", "\"lattice\" or \"random\"", "got the string \"hexagonal\""}},
    {"fill_missing_region", 7, {"missing required key 'region'", "or a [scene] box"}},
    {"fill_id_collision",
     13,
     {"[[fill]] prefix = \"p\": key 'id'", "duplicate id \"p3\"",
      "first used on line 7 by [[body]] \"p3\""}},
    {"fill_overlap_uncovered",
     14,
     {"body \"p0\" overlaps body \"A\" ([[body]] \"A\", line 7)", "no [[contact]] rule covers"}},
    {"detected_pair_contact",
     20,
     {"key 'pair'", "a scene with [[fill]] blocks takes contact rules only"}},
    {"overlapping_pair_rules",
     22,
     {"key 'groups'", "covers pairs of group \"grains\" with group \"grains\"",
      "the rule on line 16 also covers"}},
    {"overlapping_wall_rules",
     28,
     {"rule \"bodies-with-wall\"", "covers group \"grains\" with wall \"floor\"",
      "the rule on line 23 also covers"}},
    {"detected_restitution_not_tsuji",
     18,
     {"key 'restitution'", "needs law \"tsuji\"", "with law \"linear\"",
      "mass, stiffness and impact speed", "give 'c' instead"}},
    {"unknown_group", 17, {"key 'groups'", "unknown group \"grain\"", "did you mean \"grains\"?"}},
    {"rule_groups_three", 16, {"key 'groups'", "one or two group names", "array of 3"}},
    {"effective_radius_detected",
     13,
     {"[[body]] \"B\": bodies \"A\" (radius 3e-308 m) and \"B\" (radius 3e-308 m), which a rule "
      "covers",
      "effective radius a b / (a + b) of 1.5", "e-308 m", "a normal double"}},
    {"groups_with_pair", 20, {"[[contact]] A-floor: key 'groups'", "not with 'pair'"}},
    // friction keys, angular velocity, materials and model = "hertz-mindlin"
    {"friction_mu_negative",
     22,
     {"key 'mu'", "a number >= 0 (the Coulomb coefficient)", "got the float -0.1"}},
    {"friction_mu_inf", 22, {"key 'mu'", "a number >= 0", "got the float inf"}},
    {"friction_kt_missing", 18, {"missing required key 'kt'", "'kt_ratio'", "N/m^1.5"}},
    {"friction_kt_and_ratio", 24, {"key 'kt_ratio'", "either 'kt' (line", "not both"}},
    {"friction_kt_ratio_linear_law",
     23,
     {"key 'kt_ratio'", "law \"linear\" does not have for tangential = \"mindlin\"", "give 'kt'",
      "or tangential = \"linear\""}},
    {"friction_rolling_without_mu",
     23,
     {"key 'rolling_mu'", "needs friction", "mu > 0", "got mu = 0"}},
    {"friction_key_without_mu", 22, {"key 'kt'", "goes with 'mu'"}},
    {"friction_tangential_unknown",
     24,
     {"key 'tangential'", "\"mindlin\" or \"linear\"", "got the string \"coulomb\""}},
    {"friction_damping_negative", 24, {"key 'tangential_damping'", "a number >= 0"}},
    {"angular_velocity_2d_vector",
     12,
     {"key 'angular_velocity'", "one number (rad/s, about the z axis; dimension = 2)"}},
    {"angular_velocity_fixed",
     12,
     {"key 'angular_velocity'", "zero angular velocity (or none) for an immovable body"}},
    {"material_poisson_half",
     10,
     {"[[material]] \"glass\": key 'poisson_ratio'", "in (-1, 0.5)", "got the float 0.5"}},
    {"material_poisson_below", 10, {"key 'poisson_ratio'", "in (-1, 0.5)", "got the float -1.0"}},
    {"material_youngs_zero", 9, {"key 'youngs_modulus'", "a number > 0 (Pa)"}},
    {"material_friction_negative", 13, {"key 'friction'", "a number >= 0", "got the float -0.35"}},
    {"material_friction_nan", 13, {"key 'friction'", "a number >= 0", "got the float nan"}},
    {"material_rolling_without_friction",
     14,
     {"key 'rolling_friction'", "needs friction", "got friction = 0"}},
    {"material_unknown",
     17,
     {"[[body]] \"A\": key 'material'", "unknown material \"glas\"", "did you mean \"glass\"?",
      "materials: glass"}},
    {"material_undefined",
     17,
     {"[[wall]] \"floor\": key 'material'", "unknown material \"steel\"",
      "none: the scene has no [[material]] table"}},
    {"material_duplicate_id",
     16,
     {"key 'id'", "duplicate material id \"glass\"", "first on line 7"}},
    {"material_pair_same", 16, {"key 'materials'", "with itself"}},
    {"material_pair_twice",
     28,
     {"[[material_pair]] steel-glass: key 'materials'", "paired twice (first on line"}},
    {"material_pair_rolling_without_friction", 26, {"key 'rolling_friction'", "needs friction"}},
    {"model_and_law", 29, {"key 'model'", "either 'law' (line", "not both"}},
    {"model_unknown",
     29,
     {"key 'model'", "expected \"hertz-mindlin\"", "got the string \"hertz\""}},
    {"model_with_law_parameter",
     30,
     {"key 'k'", "derives the contact's parameters from the materials", "give 'law' instead"}},
    {"model_with_mu", 30, {"key 'mu'", "derives the contact's parameters from the materials"}},
    {"model_body_without_material",
     29,
     {"[[contact]] A-floor: key 'model'", "body \"A\" ([[body]] \"A\", line 15) has no 'material'",
      "materials: glass"}},
    {"model_wall_without_material",
     28,
     {"key 'model'", "wall \"floor\" ([[wall]], line", "has no 'material'"}},

};

std::string invalid_path(const std::string& name) {
    return source_path("tests/data/invalid/" + name + ".toml");
}

// The number printed after `label`, first occurrence after `section`.
double number_after(const std::string& text, const std::string& section, const std::string& label) {
    std::size_t at = text.find(label, text.find(section));
    if (at == std::string::npos) return NAN;
    return std::stod(text.substr(at + label.size(), 32));
}

const char* bundled[] = {"zhang_whiten_1", "zhang_whiten_2", "danby_elastic",   "danby_damped",
                         "settled_bed",    "granular_gas",   "oblique_friction"};

} // namespace

TEST_CASE("every invalid scene exits 2 with FILE:LINE: and its message") {
    for (const InvalidCase& c : invalid_cases) {
        CAPTURE(c.file);
        auto r = run_demlab("scene check " + invalid_path(c.file));
        CAPTURE(r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find(fmt::format("{}:{}: ", invalid_path(c.file), c.line)) !=
              std::string::npos);
        for (const auto& f : c.fragments)
            CHECK(r.output.find(f) != std::string::npos);
        for (const auto& f : c.absent)
            CHECK(r.output.find(f) == std::string::npos);
        CHECK(r.output.find("internal error") == std::string::npos);
    }
}

TEST_CASE("every file in tests/data/invalid/ has its expected message above") {
    std::set<std::string> listed, present;
    for (const auto& c : invalid_cases)
        listed.insert(c.file);
    for (const auto& e : std::filesystem::directory_iterator(source_path("tests/data/invalid")))
        if (e.path().extension() == ".toml") present.insert(e.path().stem().string());
    CHECK(listed == present);
    CHECK(present.size() >= 15);
}

TEST_CASE("a scene named \"../../escaped\" is refused and nothing is written") {
    // Run from a fresh folder two levels deep: the default output folder
    // out/NAME-run-METHOD would have been ../escaped-run-verlet before.
    namespace fs = std::filesystem;
    const fs::path root =
        fs::temp_directory_path() / fmt::format("demlab-test-name-{}", ::getpid());
    fs::remove_all(root);
    fs::create_directories(root / "a" / "b");
    const fs::path cwd = fs::current_path();
    fs::current_path(root / "a" / "b");
    const std::string scene = invalid_path("name_escape");
    std::vector<demlab::test::CommandResult> results = {
        run_demlab("run " + scene + " --method verlet --dt 1e-4"), run_demlab("reference " + scene),
        run_demlab("tradeoff " + scene),
        run_demlab("run " + invalid_path("name_nul") + " --method verlet --dt 1e-4")};
    fs::current_path(cwd);
    for (const auto& r : results) {
        CAPTURE(r.output);
        CHECK(r.status == 2);
        CHECK(r.output.find("key 'name'") != std::string::npos);
    }
    std::vector<std::string> left;
    for (const auto& e : fs::recursive_directory_iterator(root))
        left.push_back(fs::relative(e.path(), root).string());
    std::sort(left.begin(), left.end());
    CHECK(left == std::vector<std::string>{"a", "a/b"});
    fs::remove_all(root);
}

TEST_CASE("scene check accepts all bundled scenes in one call") {
    std::string args = "scene check";
    for (const char* s : bundled)
        args += " " + source_path(std::string("data/scenes/") + s + ".toml");
    auto r = run_demlab(args);
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    for (const char* s : bundled) {
        CHECK(r.output.find(fmt::format("scene {} (", s)) != std::string::npos);
        CHECK(r.output.find(fmt::format("{}.toml: ok", s)) != std::string::npos);
    }
    // Zhang & Whiten 1: free fall of 8.5 m from 1 m/s, impact speed sqrt(1 + 2 g h)
    CHECK(r.output.find(fmt::format("impact speed {:.6g} m/s", std::sqrt(1 + 2 * 9.8 * 8.5))) !=
          std::string::npos);
    // Danby: 4 m/s, 0.4 mm gap; Hertz t_c = 3.21807 (m/k)^0.4 v^-0.2 to the printed digits
    const double m = 1000 * 4.0 / 3.0 * 3.141592653589793 * 1e-6;
    CHECK(r.output.find("impact speed 4 m/s") != std::string::npos);
    CHECK(r.output.find("touches at t = 0.0001 s") != std::string::npos);
    CHECK(number_after(r.output, "scene danby_elastic", "collision time ") ==
          Approx(3.21807 * std::pow(m / 1e5, 0.4) * std::pow(4.0, -0.2)).epsilon(1e-5));
    CHECK(r.output.find("effective mass 3.63636 kg") != std::string::npos); // ZW2 A-B
    CHECK(r.output.find("steps for 10 / 50 / 200 steps per collision") != std::string::npos);
    CHECK(r.output.find("restitution target 0.8 at impact speed 4 m/s") != std::string::npos);
}

TEST_CASE("scene check sums up a detected scene instead of listing its bodies") {
    auto r = run_demlab("scene check " + source_path("data/scenes/settled_bed.toml"));
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    CHECK(r.output.find("bodies (10000; 0 immovable): radius 0.001 to 0.001 m") !=
          std::string::npos);
    CHECK(r.output.find("groups (1): grains (10000 bodies)") != std::string::npos);
    CHECK(r.output.find("box: x in [0, 0.04], y in [0, 0.04], z in [0, 0.15] m; periodic axes: "
                        "x, y") != std::string::npos);
    CHECK(r.output.find("contact rules (2; pairs found by neighbour search)") != std::string::npos);
    CHECK(r.output.find("any body with wall \"floor\": tsuji") != std::string::npos);
    CHECK(r.output.find("restitution 0.9 for every pair") != std::string::npos);
    CHECK(r.output.find("g17:") == std::string::npos); // no body listed one by one
    CHECK(r.output.size() < 5000);
}

TEST_CASE("scene check goes on after a bad file and still exits 2") {
    auto r = run_demlab("scene check " + invalid_path("unknown_law") + " " +
                        source_path("data/scenes/danby_elastic.toml"));
    CHECK(r.status == 2);
    CHECK(r.output.find("danby_elastic.toml: ok") != std::string::npos);
    CHECK(r.output.find("1 of 2 scene file(s) invalid") != std::string::npos);
    auto missing = run_demlab("scene check " + source_path("data/scenes/not_there.toml"));
    CHECK(missing.status == 2);
    CHECK(missing.output.find("not_there.toml: no such scene file") != std::string::npos);
    CHECK(run_demlab("scene check").status == 2); // SCENE is required
}

TEST_CASE("demlab laws lists every law with formula, parameters and units") {
    auto r = run_demlab("laws");
    CAPTURE(r.output);
    REQUIRE(r.status == 0);
    for (const char* s :
         {"linear", "hertz", "power", "tsuji", "kuwabara-kono", "general", "F = k x + c v",
          "F = k x^1.5 + a sqrt(m k) x^0.25 v", "F = k x^alpha + c x^beta v^gamma", "N/m^1.5",
          "N s/m", "default 1.5", "end = \"overlap\"", "restitution"})
        CHECK(r.output.find(s) != std::string::npos);
}
