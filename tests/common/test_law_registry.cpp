// The registry of law names (common/law_registry.hpp).
#include "common/errors.hpp"
#include "common/law_registry.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <string>

using namespace demlab;

namespace {
std::map<std::string, double> params_for(const LawInfo& info, double damping) {
    std::map<std::string, double> p;
    for (const ParamSpec& s : info.params)
        p[std::string(s.name)] = s.damping ? damping : s.default_value.value_or(1234.5);
    return p;
}
std::string_view name_of(const Law& law) {
    return std::visit([](const auto& l) { return l.name; }, law);
}
} // namespace

TEST_CASE("registry holds the six laws of design.md, in order") {
    std::vector<std::string> names;
    for (const LawInfo& info : law_registry())
        names.emplace_back(info.name);
    CHECK(names == std::vector<std::string>{"linear", "hertz", "power", "tsuji", "kuwabara-kono",
                                            "general"});
    CHECK(law_names() == "linear, hertz, power, tsuji, kuwabara-kono, general");
    CHECK(find_law("hretz") == nullptr);
    CHECK(find_law("") == nullptr);
}

TEST_CASE("every law round-trips name -> make -> std::visit name") {
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        REQUIRE(find_law(info.name) == &info);
        for (EndRule end : {EndRule::overlap, EndRule::force}) {
            Law law = info.make(params_for(info, 0.3), end);
            CHECK(name_of(law) == info.name);
            CHECK(end_rule(law) == end);
            std::visit([](const auto& l) { CHECK(l.k == 1234.5); }, law);
        }
    }
    Law hertz = find_law("hertz")->make({{"k", 1e5}}, EndRule::overlap);
    REQUIRE(std::holds_alternative<Hertz>(hertz));
    CHECK(kernel_law(std::get<Hertz>(hertz)).alpha == 1.5);
}

TEST_CASE("parameter specs: units, descriptions, one damping parameter per damped law") {
    const std::map<std::string, std::string> damping_param = {
        {"linear", "c"}, {"tsuji", "a"}, {"kuwabara-kono", "c"}, {"general", "c"}};
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        CHECK_FALSE(info.formula.empty());
        REQUIRE_FALSE(info.params.empty());
        CHECK(info.params[0].name == "k"); // stiffness first, always required
        CHECK_FALSE(info.params[0].default_value.has_value());
        std::set<std::string> seen;
        std::string damping;
        for (const ParamSpec& p : info.params) {
            CHECK_FALSE(p.unit.empty());
            CHECK_FALSE(p.description.empty());
            CHECK(seen.insert(std::string(p.name)).second);
            if (p.damping) {
                CHECK(damping.empty());
                damping = p.name;
                CHECK_FALSE(p.positive);       // zero damping is allowed
                CHECK(p.default_value == 0.0); // default: elastic
            }
        }
        auto it = damping_param.find(std::string(info.name));
        CHECK(damping == (it == damping_param.end() ? "" : it->second));
    }
}

TEST_CASE("damping_of and with_damping read and replace the damping parameter") {
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        Law law = info.make(params_for(info, 0.3), EndRule::force);
        bool damped = false;
        for (const ParamSpec& p : info.params)
            damped = damped || p.damping;
        if (!damped) {
            CHECK_FALSE(damping_of(law).has_value());
            CHECK_THROWS_AS(with_damping(law, 0.5), InputError);
            continue;
        }
        REQUIRE(damping_of(law).has_value());
        CHECK(*damping_of(law) == 0.3);
        Law changed = with_damping(law, 0.75);
        CHECK(*damping_of(changed) == 0.75);
        CHECK(name_of(changed) == name_of(law));
        CHECK(end_rule(changed) == EndRule::force);
        // nothing else changed: the elastic part is the same
        std::visit(
            [&](const auto& l) {
                CHECK(l.elastic(0.01) ==
                      std::visit([](const auto& o) { return o.elastic(0.01); }, law));
            },
            changed);
    }
}
