// NumericalError carries its kind from each throw site, and the studies'
// point layer (studies/run_point.hpp) maps each failure to its status and
// the status strings the study outputs have always written.
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "dem/scenes.hpp"
#include "reference/solver.hpp"
#include "studies/run_point.hpp"

#include <catch2/catch.hpp>

#include <optional>
#include <string>

using namespace demlab;
using studies::PointStatus;
using studies::StatusNames;

namespace {

// The kind of the NumericalError f throws (nullopt: it threw none).
template <class F>
std::optional<NumericalKind> kind_of(F&& f) {
    try {
        f();
    } catch (const NumericalError& e) {
        return e.kind();
    }
    return std::nullopt;
}

// A ball squeezed between two walls (test::squeeze, dem/scenes.hpp): forward
// Euler at omega dt = 5 overflows (the energy check, when not only marking,
// refuses it first); at omega dt = 0.05 the energy grows 1e108-fold.
Scene squeeze() {
    return test::squeeze(25e4);
}

dem::Options engine(const std::string& method, double dt,
                    dem::BlowUpCheck check = dem::BlowUpCheck::error) {
    dem::Options o;
    o.method = method;
    o.dt = dt;
    o.blow_up = check; // mark: the energy check marks, the overflow still throws
    return o;
}

} // namespace

TEST_CASE("NumericalError: each throw site states its kind") {
    const Scene sq = squeeze();
    CHECK(kind_of([&] { dem::run(sq, engine("fe", 0.01, dem::BlowUpCheck::mark)); }) ==
          NumericalKind::blow_up);
    CHECK(kind_of([&] { dem::run(sq, engine("fe", 1e-4)); }) == NumericalKind::energy_growth);
    CHECK(kind_of([&] { dem::run(sq, engine("verlet", 1e-4)); }) == std::nullopt);

    const test::Danby d;
    const Scene danby = d.elastic(d.t_impact() + d.t_c());
    dem::Options newton = engine("bd2", d.t_c() / 50);
    newton.newton_max_iter = 1; // one Newton update is never enough in contact
    CHECK(kind_of([&] { dem::run(danby, newton); }) == NumericalKind::newton);

    reference::Options few;
    few.max_steps = 5; // far too few for the approach and the contact
    CHECK(kind_of([&] { reference::solve(danby, few); }) == NumericalKind::cvode_failure);
    CHECK(kind_of([&] { reference::solve(danby, reference::Options{}); }) == std::nullopt);

    test::Danby huge = d; // the same contact between bodies of 1e10 m: too shallow
    huge.rq = 1e10;
    CHECK(kind_of([&] { reference::solve(huge.elastic(d.t_impact() + d.t_c()), {}); }) ==
          NumericalKind::unresolvable_scale);
}

TEST_CASE("run point: each failure maps to its status, kind and message") {
    using studies::run_guarded;
    const auto ok = run_guarded([](studies::PointOutcome&) {});
    CHECK(ok.ok());
    CHECK(ok.message.empty());
    for (NumericalKind k :
         {NumericalKind::blow_up, NumericalKind::newton, NumericalKind::table_out_of_range,
          NumericalKind::cvode_failure, NumericalKind::unresolvable_scale}) {
        const auto o = run_guarded([&](studies::PointOutcome&) { throw NumericalError(k, "why"); });
        CAPTURE(to_string(k));
        CHECK(o.status == PointStatus::numerical_error);
        CHECK(o.kind == k);
        CHECK(o.message == "why");
    }
    const auto refused = run_guarded([](studies::PointOutcome&) { throw InputError("no"); });
    CHECK(refused.status == PointStatus::unsupported);
    CHECK(refused.message == "no");
    const auto marked =
        run_guarded([](studies::PointOutcome& o) { o.fail(PointStatus::non_finite, "NaN error"); });
    CHECK(marked.status == PointStatus::non_finite);
    CHECK(marked.message == "NaN error");
    CHECK_THROWS_AS(run_guarded([](studies::PointOutcome&) { throw std::logic_error("bug"); }),
                    std::logic_error); // not the engine's: propagates

    // A real engine run: the blow-up of the squeeze.
    Result r;
    const auto blown = studies::run_point(squeeze(), engine("fe", 0.01, dem::BlowUpCheck::mark), r);
    CHECK(blown.status == PointStatus::numerical_error);
    CHECK(blown.kind == NumericalKind::blow_up);
    CHECK_THAT(blown.message, Catch::Contains("blow-up"));
    const auto fine = studies::run_point(squeeze(), engine("verlet", 1e-4), r);
    CHECK(fine.ok());
    CHECK(r.cost.steps > 0);
}

TEST_CASE("run point: the status strings of the study outputs") {
    using studies::PointOutcome;
    auto name = [](PointStatus s, NumericalKind k, StatusNames n) {
        PointOutcome o;
        o.status = s;
        o.kind = k;
        return studies::status_name(o, n);
    };
    const auto any = NumericalKind::cvode_failure;
    for (StatusNames n : {StatusNames::plain, StatusNames::by_kind}) {
        CHECK(name(PointStatus::ok, any, n) == "ok");
        CHECK(name(PointStatus::numerical_error, NumericalKind::cvode_failure, n) ==
              "numerical-error");
        CHECK(name(PointStatus::numerical_error, NumericalKind::table_out_of_range, n) ==
              "numerical-error");
        CHECK(name(PointStatus::non_finite, any, n) == "non-finite");
        CHECK(name(PointStatus::unstable, any, n) == "unstable");
        CHECK(name(PointStatus::unsupported, any, n) == "unsupported");
        CHECK(name(PointStatus::episode_mismatch, any, n) == "episodes");
        CHECK(name(PointStatus::no_separation, any, n) == "no-separation");
    }
    // tradeoff and zhang-whiten: every numerical error alike; stability
    // names blow-ups (non-finite or energy growth) and Newton failures.
    for (NumericalKind k :
         {NumericalKind::blow_up, NumericalKind::energy_growth, NumericalKind::newton})
        CHECK(name(PointStatus::numerical_error, k, StatusNames::plain) == "numerical-error");
    CHECK(name(PointStatus::numerical_error, NumericalKind::blow_up, StatusNames::by_kind) ==
          "blow-up");
    CHECK(name(PointStatus::numerical_error, NumericalKind::energy_growth, StatusNames::by_kind) ==
          "blow-up");
    CHECK(name(PointStatus::numerical_error, NumericalKind::newton, StatusNames::by_kind) ==
          "newton");
}
