// The Chung & Ooi study: each point solved by the frictional reference and
// checked (chung_ooi.hpp). The checks and their tolerances:
//  - tests 1, 2 (elastic normal impacts): maximum overlap, duration,
//    maximum force and restitution against Hertz's closed forms, 1e-9;
//  - test 3 (damped normal impacts): restitution against the normal
//    reference (reference::solve, a separate solver), 1e-10;
//  - tests 4-8 (oblique): where the reference slides from onset to
//    separation ("gross sliding"), spin, tangential and slip velocities
//    against the rigid-body impulse formulas with the reference's own e,
//    1e-8 of the impact speed (two spheres: plus twice the angle the line of
//    centres turns, which the rigid theory neglects); where it slides after
//    a brief initial stick (damped normal laws: the force at onset grows
//    faster than the Mindlin spring), the same plus the stick's bound
//    2 kappa mu J_stick/m; otherwise no closed form exists for the
//    compliant contact, and the check is self-convergence: the same point at
//    100 times looser tolerances, within 1e-8.
#include "studies/chung_ooi.hpp"

#include "common/closed_forms.hpp"
#include "common/closed_forms_oblique.hpp"
#include "common/scene_builder.hpp"
#include "reference/solver.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace demlab::studies::chung_ooi {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
namespace cf = closed_form::oblique;

// The onset frame of a point (the reference's, from its problem).
struct Frame {
    ob::Vec2 n, t;
    double vn, u, wa, wb, vt, sgn;
};
Frame frame(const Point& p, const ob::Result& r) {
    const ob::Problem& pr = p.problem;
    Frame f{r.n0, r.t0, r.vn_in, r.u_in, pr.a.spin, pr.b ? pr.b->spin : 0.0, r.vt_in, 1.0};
    f.sgn = f.vt < 0 ? -1.0 : f.vt > 0 ? 1.0 : (f.u < 0 ? -1.0 : 1.0);
    return f;
}

double radius_b(const Point& p) {
    return p.problem.b ? p.problem.b->radius : 0.0;
}

Quantities measure(const Point& p, const Frame& f, double vn_out, double u_out, double wa_out,
                   double vt_out) {
    Quantities q;
    const double mu = p.problem.friction.mu, ra = p.problem.a.radius;
    q.en = -vn_out / f.vn;
    q.et = f.u != 0 ? u_out / f.u : nan;
    q.spin = f.sgn * wa_out;
    q.vt = f.sgn * vt_out;
    const double scale = mu * (1 + q.en) * f.vn;
    q.psi1 = mu > 0 ? 2 * f.sgn * f.vt / scale : nan;
    q.psi2 = mu > 0 ? 2 * q.vt / scale : nan;
    q.angle = std::atan2(q.vt, -vn_out) * 180 / std::numbers::pi;
    q.spin_n = mu > 0 ? ra * q.spin / (mu * f.vn) : nan;
    return q;
}

// The rebound in the onset frame from the bodies after the impact (the
// rigid theory's fixed normal; an engine's state after any free flight
// gives the same numbers).
struct Out {
    double vn, u, wa, wb, vt; // vn: the overlap rate (< 0 receding)
};
Out out_of(const Point& p, const Frame& f, const ob::Bodies& after) {
    const ob::Vec2 vrel = after.va - after.vb;
    const double u = vrel.dot(f.t);
    return {-vrel.dot(f.n), u, after.wa, after.wb,
            u - (p.problem.a.radius * after.wa + radius_b(p) * after.wb)};
}

Quantities measure(const Point& p, const Frame& f, const Out& o) {
    return measure(p, f, o.vn, o.u, o.wa, o.vt);
}

cf::Impact impact(const Point& p, const Frame& f, double e) {
    const ob::Problem& pr = p.problem;
    cf::Impact c;
    c.m = pr.b ? pr.a.mass * pr.b->mass / (pr.a.mass + pr.b->mass) : pr.a.mass;
    c.ra = pr.a.radius;
    c.rb = radius_b(p);
    c.ia = pr.a.moment();
    c.ib = pr.b ? pr.b->moment() : 0.0;
    c.vn = f.vn;
    c.u = f.u;
    c.wa = f.wa;
    c.wb = f.wb;
    c.e = e;
    c.mu = pr.friction.mu;
    return c;
}

std::string event_string(const ob::Result& r) {
    std::string s;
    for (const auto& e : r.events) {
        const char* k = "";
        switch (e.kind) {
        case ob::Kind::onset:
            k = "onset";
            break;
        case ob::Kind::max_overlap:
            k = "max";
            break;
        case ob::Kind::stick_to_slip:
            k = "S";
            break;
        case ob::Kind::slip_to_stick:
            k = "s";
            break;
        case ob::Kind::truncation:
            k = "T";
            break;
        case ob::Kind::force_zero:
            k = "F0";
            break;
        case ob::Kind::separation:
            k = "separation";
            break;
        }
        if (!s.empty()) s += ' ';
        s += k;
    }
    return s;
}

// The normal impulse before the reference slides for good: 0 when it
// slides from onset to separation, that of the end of an initial stick when
// it slides after it, NaN when it sticks again later (or never slides).
double impulse_before_sliding(const ob::Result& r) {
    double j = std::numeric_limits<double>::quiet_NaN();
    bool slipping = false;
    for (const auto& e : r.events) {
        if (e.kind == ob::Kind::stick_to_slip && std::isnan(j)) {
            j = e.impulse_n;
            slipping = true;
        }
        if (e.kind == ob::Kind::slip_to_stick || e.kind == ob::Kind::truncation ||
            e.kind == ob::Kind::force_zero)
            return std::numeric_limits<double>::quiet_NaN();
    }
    return slipping ? j : std::numeric_limits<double>::quiet_NaN();
}

// Largest difference of two rebounds' u, ra wa, rb wb and vt, over the
// speed scale of the impact.
double rebound_difference(const Point& p, const Frame& f, double du, double dwa, double dwb,
                          double dvt) {
    const double scale = std::max({f.vn, std::abs(f.u), std::abs(f.vt)});
    return std::max({std::abs(du), p.problem.a.radius * std::abs(dwa), radius_b(p) * std::abs(dwb),
                     std::abs(dvt)}) /
           scale;
}

void check_normal(const Point& p, const Frame& f, Row& row) {
    const ob::Problem& pr = p.problem;
    const double m = pr.b ? pr.a.mass * pr.b->mass / (pr.a.mass + pr.b->mass) : pr.a.mass;
    const double k = std::visit([](const auto& l) { return l.k; }, pr.law);
    row.xmax = row.ref.max_overlap;
    row.tc = row.ref.separation - row.ref.onset;
    row.fmax = k * std::pow(row.xmax, 1.5);
    row.xmax_cf = closed_form::power_max_overlap(m, k, 1.5, f.vn);
    row.tc_cf = closed_form::power_collision_time(m, k, 1.5, f.vn);
    row.fmax_cf = k * std::pow(row.xmax_cf, 1.5);
    row.closed = row.q;
    row.closed.en = 1;
    row.check = "Hertz";
    row.tolerance = 1e-9;
    row.error = std::max({std::abs(row.xmax / row.xmax_cf - 1), std::abs(row.tc / row.tc_cf - 1),
                          std::abs(row.fmax / row.fmax_cf - 1), std::abs(row.q.en - 1)});
}

void check_damped_normal(const Point& p, const Frame& f, Row& row) {
    const ob::Problem& pr = p.problem;
    const double tc = row.ref.separation - row.ref.onset;
    const Scene s =
        SceneBuilder("chung-ooi-3", 2)
            .end_time(2 * tc)
            .sample_dt(tc)
            .body("ball", pr.a.mass, pr.a.radius, Vec3(0, pr.a.radius, 0), Vec3(0, -f.vn, 0))
            .wall("plane", Vec3::Zero())
            .contact("ball", "plane", pr.law)
            .build();
    const Result n = reference::solve(s, reference::Options{});
    row.closed = row.q;
    row.closed.en = n.episodes.empty() ? nan : n.episodes[0].restitution;
    row.check = "normal reference";
    row.tolerance = 1e-10;
    row.error = std::abs(row.q.en - row.closed.en);
}

void check_oblique(const Point& p, const Frame& f, double rtol, Row& row) {
    const cf::Rebound g = cf::rigid(impact(p, f, row.q.en));
    row.closed = measure(p, f, -row.q.en * f.vn, g.u, g.wa, g.vt);
    const double j_stick = impulse_before_sliding(row.ref);
    if (std::isfinite(j_stick)) {
        // Sliding from onset: the impulse formulas hold exactly. Sliding
        // after an initial stick of normal impulse j_stick: the stick's
        // tangential impulse is within mu j_stick of 0, so the rebound is
        // within 2 kappa mu j_stick/m of them; checked while that bound is
        // below 1e-3 of the impact speed (a brief stick), else below.
        const cf::Impact c = impact(p, f, row.q.en);
        const cf::Rebound s = cf::sliding(c);
        const double scale = std::max({f.vn, std::abs(f.u), std::abs(f.vt)});
        const double bound = 2 * c.kappa() * c.mu * j_stick / (c.m * scale);
        if (bound <= 1e-3) {
            row.check = j_stick == 0 ? "gross sliding" : "sliding after a brief stick";
            row.tolerance = 1e-8 + 2 * std::abs(row.ref.rotation) + bound;
            const Out o = out_of(p, f, row.ref.after);
            row.error = rebound_difference(p, f, o.u - s.u, o.wa - s.wa, o.wb - s.wb, o.vt - s.vt);
            return;
        }
    }
    const ob::Result loose = ob::solve(p.problem, ob::Options{.rtol = 100 * rtol, .atol = 1e-13});
    const Out o = out_of(p, f, row.ref.after), l = out_of(p, f, loose.after);
    row.check = "self-convergence";
    row.tolerance = 1e-8;
    row.error = rebound_difference(p, f, o.u - l.u, o.wa - l.wa, o.wb - l.wb, o.vt - l.vt);
}

} // namespace

Quantities quantities(const Point& p, const ob::Bodies& after) {
    return quantities(p, ob::solve(p.problem), after);
}

Quantities quantities(const Point& p, const ob::Result& ref, const ob::Bodies& after) {
    const Frame f = frame(p, ref);
    return measure(p, f, out_of(p, f, after));
}

bool Curve::pass() const {
    return std::all_of(rows.begin(), rows.end(), [](const Row& r) { return r.pass; });
}

bool StudyResult::pass() const {
    return std::all_of(curves.begin(), curves.end(), [](const Curve& c) { return c.pass(); });
}

Curve reference_curve(const Case& c, double rtol) {
    Curve out;
    out.c = c;
    for (const Point& p : c.points) {
        Row row;
        row.x = p.x;
        row.ref = ob::solve(p.problem, ob::Options{.rtol = rtol});
        const Frame f = frame(p, row.ref);
        row.q = measure(p, f, out_of(p, f, row.ref.after));
        row.events = event_string(row.ref);
        if (c.test <= 2)
            check_normal(p, f, row);
        else if (c.test == 3)
            check_damped_normal(p, f, row);
        else
            check_oblique(p, f, rtol, row);
        row.pass = row.error <= row.tolerance;
        out.rows.push_back(std::move(row));
    }
    return out;
}

StudyResult run_study(const Options& opt, const std::vector<EngineCurve>& engines) {
    StudyResult r;
    for (int t : opt.tests)
        for (const Case& c : cases(t, opt.points))
            r.curves.push_back(reference_curve(c, opt.rtol));
    r.engines = engines;
    for (const Curve& c : r.curves)
        for (const std::string& m : opt.engine_methods)
            for (int n : opt.engine_steps)
                r.engines.push_back(engine_curve(c, m, n));
    write_outputs(opt, r);
    return r;
}

} // namespace demlab::studies::chung_ooi
