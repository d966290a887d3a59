// Regression cases without solvers: bands, classification, staleness.
#include "studies/regress.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace demlab;
using namespace demlab::studies::regress;

namespace {

std::string fixture_text(const std::string& name) {
    std::ifstream in(test::source_path("tests/data/regress/" + name));
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
    auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

Figure figure(const std::string& name, double value, double lo, double hi) {
    Figure f;
    f.name = name;
    f.unit = "m";
    f.value = value;
    f.band = {lo, hi, false};
    return f;
}

// A golden case describing `s`, with no figures.
Golden golden_of(const Scene& s) {
    Golden g;
    g.file = "case.json";
    g.scene_path = "scene.toml";
    g.scene_id = s.name;
    g.scene_hash = s.hash;
    g.definition_hash = definition_hash(s);
    g.contacts = contact_records(s);
    return g;
}

} // namespace

TEST_CASE("regress: the derived band is the measured value +- relative part + reference error") {
    BandRule rule; // relative = 1e-3, no cap
    Band b = derive_band(2.0, 0.01, rule);
    CHECK(b.lo == Approx(2.0 - 0.002 - 0.01));
    CHECK(b.hi == Approx(2.0 + 0.002 + 0.01));
    CHECK_FALSE(b.capped);
    // a large reference error cannot push the lower end below 0
    b = derive_band(1e-3, 1.0, rule);
    CHECK(b.lo == 0.0);
    CHECK(b.hi == Approx(1.0 + 1e-3 + 1e-6));
    // an unknown reference error counts as 0; an unmeasurable value has no band
    b = derive_band(1.0, demlab::nan, rule);
    CHECK(b.hi == Approx(1.001));
    CHECK(std::isnan(derive_band(demlab::nan, 0.0, rule).hi));
}

TEST_CASE("regress: a band is never wider than the user asked") {
    BandRule rule;
    rule.tolerance = 0.005; // narrower than 1e-3 + reference error 0.01 on 1.0
    Band b = derive_band(1.0, 0.01, rule);
    CHECK(b.capped);
    CHECK(b.lo == Approx(0.995));
    CHECK(b.hi == Approx(1.005));
    rule.tolerance.reset();
    rule.abs_tolerance = 1e-4;
    b = derive_band(1.0, 0.01, rule);
    CHECK(b.hi == Approx(1.0001));
    // a cap wider than the derived band changes nothing
    rule.abs_tolerance = 1.0;
    b = derive_band(1.0, 0.01, rule);
    CHECK_FALSE(b.capped);
    CHECK(b.hi == Approx(1.011));
}

TEST_CASE("regress: figures are ok inside the band, improved below, regressed above") {
    const Figure f = figure("position.max", 1.0, 0.9, 1.1);
    CHECK(classify(f, 1.05).status == Status::ok);
    CHECK(classify(f, 0.9).status == Status::ok);
    CHECK(classify(f, 1.1).status == Status::ok);
    CHECK(classify(f, 0.89).status == Status::improved);
    CHECK(classify(f, 1.11).status == Status::regressed);
    CHECK(classify(f, std::nullopt).status == Status::regressed);
    CHECK(classify(f, demlab::nan).status == Status::regressed);
    Figure unmeasured = figure("a-b#0.restitution", demlab::nan, demlab::nan, demlab::nan);
    CHECK(classify(unmeasured, demlab::nan).status == Status::ok);
    CHECK(classify(unmeasured, 0.1).status == Status::regressed);
}

TEST_CASE("regress: one figure above its band makes the case regressed") {
    Golden g;
    g.figures = {figure("position.max", 1.0, 0.9, 1.1), figure("position.rms", 0.5, 0.4, 0.6)};
    auto now = [](double a, double b) {
        return std::vector<Figure>{figure("position.max", a, 0, 0),
                                   figure("position.rms", b, 0, 0)};
    };
    CHECK(compare(g, now(1.0, 0.5)).status == Status::ok);
    CHECK(compare(g, now(0.5, 0.5)).status == Status::improved);
    CHECK(compare(g, now(0.5, 0.7)).status == Status::regressed);
    // a figure that is not measured any more
    CaseResult r = compare(g, {figure("position.max", 1.0, 0, 0)});
    CHECK(r.status == Status::regressed);
    REQUIRE(r.figures.size() == 2);
    CHECK(r.figures[1].note == "not measured any more");
}

TEST_CASE("regress: a changed law or scene definition is stale, a changed comment is not") {
    const std::string text = fixture_text("tiny_bounce.toml");
    const Scene s = parse_scene(text, "tiny_bounce.toml");
    const Golden g = golden_of(s);
    CHECK(stale_reasons(g, s).empty());

    const Scene comment = parse_scene("# another comment\n" + text, "tiny_bounce.toml");
    CHECK(comment.hash != s.hash);
    CHECK(stale_reasons(g, comment).empty());

    const Scene stiffer = parse_scene(replaced(text, "\nk = 1e4\n", "\nk = 1.01e4\n"), "x.toml");
    auto why = stale_reasons(g, stiffer);
    REQUIRE(why.size() == 1);
    CHECK_THAT(why[0], Catch::Contains("law of contact ball-floor changed") &&
                           Catch::Contains("k=10100") && Catch::Contains("k=10000"));

    const Scene heavier = parse_scene(replaced(text, "mass = 1.0", "mass = 1.5"), "x.toml");
    why = stale_reasons(g, heavier);
    REQUIRE(why.size() == 1);
    CHECK_THAT(why[0], Catch::Contains("changed (bodies, walls, times or pairs)"));

    const Scene longer = parse_scene(replaced(text, "end_time = 0.12", "end_time = 0.2"), "x.toml");
    CHECK(stale_reasons(g, longer).size() == 1);

    const Scene force_end =
        parse_scene(replaced(text, "c = 2.0", "c = 2.0\nend = \"force\""), "x.toml");
    CHECK(stale_reasons(g, force_end).size() == 1);
}

TEST_CASE("regress: a restitution target is part of the law, its placeholder damping is not") {
    const std::string text = fixture_text("tiny_pair.toml");
    const Scene s = parse_scene(text, "tiny_pair.toml");
    REQUIRE(s.contacts.size() == 2);
    CHECK(law_parameters(s.contacts[0]) == "hertz (power) k=1000000 alpha=1.5 end=overlap");
    CHECK(law_parameters(s.contacts[1]) ==
          "tsuji (tsuji) k=1000000 a=calibrated end=overlap restitution=0.7 impact_speed=first");
    const Golden g = golden_of(s);
    const Scene other =
        parse_scene(replaced(text, "restitution = 0.7", "restitution = 0.75"), "x.toml");
    auto why = stale_reasons(g, other);
    REQUIRE(why.size() == 1);
    CHECK_THAT(why[0], Catch::Contains("b-w") && Catch::Contains("restitution=0.75"));
}
