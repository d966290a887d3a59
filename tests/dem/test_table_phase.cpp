// The curve step's phase inversion (dem/table_curve.cpp): the time on the
// curve where the interpolant's phase equals a state's is its root to
// rounding, found in a few Newton iterates (quadratic: the interpolant's own
// derivative), and the step is continuous in the state across the end of
// the curve, where the inversion used to jump (docs/table-method.md,
// section 7: zhang_whiten_2, the B-C contact at t = 5.043 s).
#include "common/laws.hpp"
#include "common/table_file.hpp"
#include "dem/table_curve.hpp"
#include "reference/table_builder.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

using namespace demlab;

namespace {

constexpr double u = std::numeric_limits<double>::epsilon() / 2; // unit roundoff

// The phase-equivalent error of one inversion: the residual's rounding (a
// difference of two products of the interpolant, within 8u of the phase's
// radius) and the phase's own in atan2, pow, cos and sin (within 2u of pi
// each); 16u pi bounds them. The iteration's truncation (the square of a
// last step below 1e-8 of the interval) is far below it.
constexpr double phase_error = 16 * u * M_PI;

// The interpolant's phase at t (what the inversion solves for).
double phase_at(const table::Curve& c, double t) {
    const table::CurveState s = table::curve_state(c, t);
    return c.form.phase(s.x, s.v);
}

} // namespace

TEST_CASE("table-curve: the phase inversion is the interpolant's root to rounding, in at most 3 "
          "Newton iterates") {
    // Tsuji as in example 1 (a = 0.4) and example 2's A-B (a = 0.9), Hertz,
    // linear zeta = 0.3 (phase exponent 1).
    const std::vector<table::NormalForm> forms = {
        {1.5, 0.25, 1.0, 0.4}, {1.5, 0.25, 1.0, 0.9}, {1.5, 0.25, 1.0, 0.0}, {1.0, 0.0, 1.0, 0.6}};
    for (const table::NormalForm& f : forms) {
        CAPTURE(f.alpha, f.lambda);
        auto curve = std::make_shared<const table::Curve>(reference::build_curve(f));
        const dem::CurveLookup cl(curve, 1.0);
        std::mt19937_64 rng(19);
        std::uniform_real_distribution<double> any(0, curve->samples().phase.back());
        long iterates = 0;
        int most = 0;
        double worst = 0;
        const int n = 4000;
        for (int k = 0; k < n; ++k) {
            const double ph = any(rng);
            int it = 0;
            const double t = cl.time_at_phase(ph, &it);
            iterates += it;
            most = std::max(most, it);
            worst = std::max(worst, std::abs(phase_at(*curve, t) - ph));
        }
        CHECK(worst <= phase_error);
        CHECK(most <= 3);
        CHECK(static_cast<double>(iterates) / n <= 2.5);
    }
}

TEST_CASE("table-curve: the step is continuous in the state near the end of the curve "
          "(zhang_whiten_2's B-C contact)") {
    // Example 2's B-C contact (tsuji k = 50 000, a = 0.4, m_eff = 40 kg, step
    // 1 ms) at the state where the inversion jumped: the step's dv moved by
    // 2.5e-9 between overlaps 6e-17 apart (docs/table-method.md, section 7).
    const double k = 50000, m = 40, h = 0.001, km = k / m;
    auto curve = std::make_shared<const table::Curve>(reference::build_curve(Tsuji{k, 0.4}, m));
    const dem::CurveLookup cl(curve, km);
    const table::Curve& c = *curve;
    const std::size_t n = c.t.size();
    const table::CurveSamples& d = c.samples();
    // The overlap whose state with rate v < 0 has sample i's phase (a
    // boundary between two intervals of the inversion).
    const auto at_sample = [&](double v, std::size_t i) {
        const double y = std::abs(v) * d.lift[i] / std::abs(c.v[i]);
        return std::pow(y * y / km, 1 / 2.5);
    };
    struct Scan {
        double x, v;
    };
    std::vector<Scan> scans = {{0.0034994728680181, -4.186}};
    for (const std::size_t i : {n - 60, n - 54, n - 20, n - 3})
        scans.push_back({at_sample(-4.186, i), -4.186});
    scans.push_back({at_sample(-1.0, n - 10), -1.0});
    for (const Scan& sc : scans) {
        CAPTURE(sc.x, sc.v);
        const auto dv = [&](double x) {
            const dem::TableStep s = cl.step(x, sc.v, h);
            REQUIRE(s.status == dem::TableStep::ok);
            return s.inc.dv;
        };
        const auto phase = [&](double x) {
            return std::atan2(std::sqrt(km * std::pow(x, 2.5)), sc.v);
        };
        // The step's slope in the phase, from a central difference far above
        // rounding: the smooth part of the change between two scanned states.
        const double e = 1e-7 * sc.x;
        const double slope =
            std::abs((dv(sc.x + e) - dv(sc.x - e)) / (phase(sc.x + e) - phase(sc.x - e)));
        // States 2000 apart, centred on the scan's, each step of the overlap
        // an ulp or what moves the phase by about an ulp of pi, whichever is
        // larger (near the end an ulp of the overlap leaves the phase).
        const double dphdx = std::abs(phase(sc.x + e) - phase(sc.x - e)) / (2 * e);
        const double step = std::max(std::nextafter(sc.x, 1.0) - sc.x, 4.5e-16 / dphdx);
        // Bound on the change of dv between neighbouring states: the slope
        // times their phase difference and both inversions' phase errors,
        // plus the rounding of dv = v0 (v*_1 - v*_0) itself (a difference of
        // rates of order |v|: 8u |v|).
        double x = sc.x - 1000 * step;
        double prev = dv(x), prev_ph = phase(x), worst = 0;
        for (int k = 0; k < 2000; ++k) {
            x += step;
            const double now = dv(x), ph = phase(x);
            const double bound =
                slope * (std::abs(ph - prev_ph) + 2 * phase_error) + 8 * u * std::abs(sc.v);
            worst = std::max(worst, std::abs(now - prev) / bound);
            prev = now, prev_ph = ph;
        }
        CHECK(worst <= 1);
    }
}
