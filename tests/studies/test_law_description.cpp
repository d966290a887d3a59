// A law describes itself (common/law_param.hpp): for every registry row the
// generated pieces (make, get/set, damping_of/with_damping, is_damped,
// law_params, the regress contact hash) agree with the law type's params
// list, parameter by parameter.
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "studies/regress.hpp"

#include <catch2/catch.hpp>

#include <map>
#include <set>
#include <string>

using namespace demlab;
using demlab::studies::regress::law_parameters;

namespace {

// Parameter i gets 1.25 + 0.5 i: distinct, and valid for > 0 and >= 0.
double distinct(std::size_t i) {
    return 1.25 + 0.5 * static_cast<double>(i);
}

std::map<std::string, double> distinct_params(const LawInfo& info) {
    std::map<std::string, double> p;
    for (std::size_t i = 0; i < info.params.size(); ++i)
        p[std::string(info.params[i].name)] = distinct(i);
    return p;
}

// One Contact, no scene: law_parameters reads only the contact itself.
Contact contact_with(const Law& law) {
    Contact c;
    c.law = law;
    c.m_eff = 1;
    c.r_eff = 1;
    return c;
}

} // namespace

TEST_CASE("law description: make round-trips every parameter through the generated accessors") {
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        for (EndRule end : {EndRule::overlap, EndRule::force}) {
            const Law law = info.make(distinct_params(info), end);
            CHECK(law.index() == info.index);
            CHECK(&law_info(law) == &info);
            CHECK(law_name(law) == info.name); // hertz is "hertz", not "power"
            CHECK(end_rule(law) == end);
            const auto values = law_params(law);
            REQUIRE(values.size() == info.params.size());
            for (std::size_t i = 0; i < info.params.size(); ++i) {
                CAPTURE(info.params[i].name);
                CHECK(info.get(law, i) == distinct(i));
                CHECK(values[i].first == info.params[i].name);
                CHECK(values[i].second == distinct(i));
            }
        }
        // A missing key is an internal error, not a default silently used.
        auto partial = distinct_params(info);
        partial.erase(std::string(info.params.back().name));
        CHECK_THROWS_AS(info.make(partial, EndRule::overlap), InputError);
    }
}

TEST_CASE("law description: set changes exactly one parameter") {
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        const Law law = info.make(distinct_params(info), EndRule::overlap);
        for (std::size_t i = 0; i < info.params.size(); ++i) {
            CAPTURE(info.params[i].name);
            const Law changed = info.set(law, i, 99.5);
            for (std::size_t j = 0; j < info.params.size(); ++j)
                CHECK(info.get(changed, j) == (j == i ? 99.5 : distinct(j)));
            CHECK(end_rule(changed) == EndRule::overlap);
        }
    }
}

TEST_CASE("law description: damping_of, with_damping and is_damped follow the damping param") {
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        const Law law = info.make(distinct_params(info), EndRule::force);
        std::optional<std::size_t> d;
        for (std::size_t i = 0; i < info.params.size(); ++i)
            if (info.params[i].damping) d = i;
        if (!d) {
            CHECK_FALSE(damping_of(law).has_value());
            CHECK_THROWS_AS(with_damping(law, 0.5), InputError);
            CHECK_FALSE(is_damped(law));
            continue;
        }
        REQUIRE(damping_of(law).has_value());
        CHECK(*damping_of(law) == info.get(law, *d));
        CHECK(is_damped(law));
        const Law changed = with_damping(law, 0.75);
        for (std::size_t j = 0; j < info.params.size(); ++j)
            CHECK(info.get(changed, j) == (j == *d ? 0.75 : distinct(j)));
        CHECK(end_rule(changed) == EndRule::force);
        CHECK_FALSE(is_damped(with_damping(law, 0)));
    }
}

TEST_CASE("law description: the regress contact hash changes with every single parameter") {
    for (const LawInfo& info : law_registry()) {
        CAPTURE(info.name);
        const Law law = info.make(distinct_params(info), EndRule::overlap);
        const std::string base = law_parameters(contact_with(law));
        CHECK(base.rfind(std::string(info.name) + " (", 0) == 0);
        std::set<std::string> seen{base};
        for (std::size_t i = 0; i < info.params.size(); ++i) {
            CAPTURE(info.params[i].name);
            const std::string s = law_parameters(contact_with(info.set(law, i, 99.5)));
            CHECK(seen.insert(s).second); // differs from the base and from every other change
        }
        const Law force = info.make(distinct_params(info), EndRule::force);
        CHECK(seen.insert(law_parameters(contact_with(force))).second);
    }
    // hertz keeps the text its golden cases were hashed from.
    CHECK(law_parameters(contact_with(Hertz{1e6})) ==
          "hertz (power) k=1000000 alpha=1.5 end=overlap");
}

TEST_CASE("law description: hertz evaluates exactly as the power law with alpha = 1.5") {
    const Hertz h{2.5e5};
    const PowerLaw p{2.5e5, 1.5};
    for (double x : {-1e-3, 0.0, 1e-7, 3e-4, 0.02})
        for (double v : {-2.0, 0.0, 1.5}) {
            CHECK(h.force(x, v, 0.3) == p.force(x, v, 0.3));
            CHECK(h.dforce_dx(x, v, 0.3) == p.dforce_dx(x, v, 0.3));
            CHECK(h.dforce_dv(x, v, 0.3) == p.dforce_dv(x, v, 0.3));
            CHECK(h.energy(x) == p.energy(x));
        }
    static_assert(std::is_same_v<kernel_law_t<Hertz>, PowerLaw>);
    static_assert(std::is_same_v<kernel_law_t<Tsuji>, Tsuji>);
}
