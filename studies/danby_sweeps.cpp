#include "studies/danby_sweeps.hpp"

#include "common/budget.hpp"
#include "common/errors.hpp"
#include "studies/sweep.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

namespace demlab::studies::danby {
namespace {

constexpr double resolution_333 = 1 / 3e-3; // Danby's dt* = 3e-3 (their "a = 333")

std::vector<double> lin_spaced(double lo, double hi, int n) {
    std::vector<double> v;
    if (n == 1) return {lo};
    for (int i = 0; i < n; ++i)
        v.push_back(lo + (hi - lo) * i / (n - 1));
    return v;
}

int points_or(const SweepOptions& o, int normal, int quick) {
    if (o.points < 0) throw InputError(fmt::format("--points: expected >= 1, got {}", o.points));
    if (o.points > max_study_points)
        throw InputError(fmt::format("--points: {} points exceed the study budget of {} (each "
                                     "point is a run)",
                                     o.points, max_study_points));
    return o.points > 0 ? o.points : (o.quick ? quick : normal);
}

// The cases of a sweep: elastic alphas and damped restitutions.
std::vector<Case> make_cases(const SweepOptions& o) {
    std::vector<Case> cases;
    auto elastic = [&](double alpha) {
        Case c;
        c.collision.alpha = alpha;
        c.exact = elastic_exact(alpha);
        cases.push_back(c);
    };
    std::vector<double> es;
    switch (o.sweep) {
    case Sweep::dt:
    case Sweep::nfm:
        elastic(1.5);
        es = {0.8};
        break;
    case Sweep::alpha:
        for (double alpha : {0.5, 1.0, 1.5, 2.0, 2.5})
            elastic(alpha);
        break;
    case Sweep::restitution:
        es = lin_spaced(0.5, 1.0, points_or(o, 11, 3));
        break;
    }
    std::vector<Case> damped(es.size());
    parallel_for(
        es.size(),
        [&](std::size_t i) {
            DampedCase d = damped_case(es[i], o.reference, o.beta);
            damped[i] = {d.collision, d.exact};
        },
        "danby: calibrating restitution", o.threads);
    cases.insert(cases.end(), damped.begin(), damped.end());
    return cases;
}

// The number of cases make_cases makes (known before any is calibrated).
std::size_t case_count(const SweepOptions& o) {
    switch (o.sweep) {
    case Sweep::dt:
    case Sweep::nfm:
        return 2;
    case Sweep::alpha:
        return 5;
    case Sweep::restitution:
        return static_cast<std::size_t>(points_or(o, 11, 3));
    }
    return 0;
}

std::vector<Point> make_points(const SweepOptions& o, const std::vector<std::string>& methods,
                               std::size_t ncases) {
    std::vector<double> as, nfms;
    switch (o.sweep) {
    case Sweep::dt:
    case Sweep::alpha:
        as = o.quick ? log_spaced(5, 1000, points_or(o, 34, 9))
                     : log_spaced(5, 1e4, points_or(o, 34, 9));
        nfms = o.nfms.empty() ? std::vector<double>{0.0, 0.5} : o.nfms;
        break;
    case Sweep::nfm:
        as = {resolution_333};
        nfms = lin_spaced(-0.5, 0.5, points_or(o, 41, 11));
        break;
    case Sweep::restitution:
        as = {resolution_333};
        nfms = o.nfms.empty() ? std::vector<double>{0.0, 0.5} : o.nfms;
        break;
    }
    // Checked before any point is made: methods x cases x N_FM values x steps.
    const double total = static_cast<double>(methods.size()) * static_cast<double>(ncases) *
                         static_cast<double>(nfms.size()) * static_cast<double>(as.size());
    if (total > static_cast<double>(max_study_points))
        throw InputError(fmt::format("--points/--nfm/--methods: {:.0f} sweep points ({} methods x "
                                     "{} cases x {} N_FM values x {} steps) exceed the study "
                                     "budget of {} points",
                                     total, methods.size(), ncases, nfms.size(), as.size(),
                                     max_study_points));
    std::vector<Point> pts;
    for (const auto& m : methods)
        for (std::size_t c = 0; c < ncases; ++c)
            for (double nfm : nfms)
                for (double a : as) {
                    Point p;
                    p.method = m;
                    p.nominal_order = dem::find_scheme(m)->order;
                    p.case_index = static_cast<int>(c);
                    p.a = a;
                    p.nfm = nfm;
                    pts.push_back(p);
                }
    return pts;
}

} // namespace

const char* to_string(Sweep s) {
    switch (s) {
    case Sweep::dt:
        return "dt";
    case Sweep::nfm:
        return "nfm";
    case Sweep::alpha:
        return "alpha";
    case Sweep::restitution:
        return "restitution";
    }
    return "?";
}

Sweep parse_sweep(const std::string& name) {
    for (Sweep s : {Sweep::dt, Sweep::nfm, Sweep::alpha, Sweep::restitution})
        if (name == to_string(s)) return s;
    throw InputError(
        fmt::format("--sweep: expected one of dt, nfm, alpha, restitution, got \"{}\"", name));
}

std::vector<std::string> classic_schemes() {
    std::vector<std::string> names;
    for (const auto& s : dem::schemes())
        if (!s.name.starts_with("table")) names.emplace_back(s.name);
    return names;
}

std::vector<std::string> resolve_methods(const std::vector<std::string>& names) {
    if (names.empty()) return classic_schemes();
    std::vector<std::string> out;
    for (const auto& n : names) {
        if (!dem::find_scheme(n))
            throw InputError(fmt::format("--methods: unknown scheme \"{}\" (expected one of: {})",
                                         n, dem::scheme_names()));
        if (std::find(out.begin(), out.end(), n) == out.end()) out.push_back(n);
    }
    return out;
}

std::vector<double> log_spaced(double lo, double hi, int n) {
    if (n == 1) return {lo};
    std::vector<double> v;
    for (int i = 0; i < n; ++i)
        v.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / (n - 1)));
    return v;
}

void run_point(Point& p, const Case& c, const dem::Options& engine, int free_steps) {
    p.dt = c.exact.duration / p.a;
    const Placement pl = place(c.exact, p.dt, p.nfm, free_steps);
    const Scene scene = make_scene(c.collision, pl);
    dem::Options o = engine;
    o.method = p.method;
    o.dt = p.dt;
    o.sample_dt = pl.end_time;
    o.record_trajectory = false;
    o.blow_up = dem::BlowUpCheck::mark;
    Result r;
    p.outcome = studies::run_point(scene, o, r);
    // The sweep's options are checked before any point: a refusal is not a point's.
    if (p.outcome.status == PointStatus::unsupported) throw InputError(p.outcome.message);
    if (!p.ok()) return;
    p.cost = r.cost;
    p.unstable = r.unstable;
    if (r.episodes.size() != 1) {
        p.outcome.fail(PointStatus::episode_mismatch,
                       fmt::format("{} contact episodes (expected one)", r.episodes.size()));
        return;
    }
    const Episode& ep = r.episodes[0];
    p.epsilon = (ep.max_overlap - c.exact.max_overlap) / c.exact.max_overlap;
    p.restitution = ep.restitution;
    p.restitution_error = ep.restitution - c.exact.restitution;
    p.duration_error = (ep.duration() - c.exact.duration) / c.exact.duration;
    if (!std::isfinite(p.epsilon))
        p.outcome.fail(PointStatus::non_finite, "no maximum overlap");
    else if (!std::isfinite(ep.separation))
        p.outcome.fail(PointStatus::no_separation,
                       fmt::format("contact still open at t = {} s", pl.end_time));
}

SeriesFit fit_series(const SweepResult& r, const std::string& method, int case_index, double nfm) {
    SeriesFit s;
    s.method = method;
    s.case_index = case_index;
    s.nfm = nfm;
    std::vector<double> a, eps;
    for (const Point& p : r.points)
        if (p.method == method && p.case_index == case_index && p.nfm == nfm) {
            s.nominal_order = p.nominal_order;
            a.push_back(p.a);
            eps.push_back(p.ok() ? p.epsilon : nan);
        }
    const bool damped = r.cases[case_index].collision.damped();
    FitWindow w;
    w.floor = damped ? r.fit_floor_damped : r.fit_floor_elastic;
    w.ceiling = r.fit_ceiling;
    s.fits.push_back(fit_order(a, eps, w));
    w.label = "low-a";
    w.a_max = r.split_a;
    s.fits.push_back(fit_order(a, eps, w));
    w.label = "high-a";
    w.a_min = r.split_a;
    w.a_max = 1e300;
    s.fits.push_back(fit_order(a, eps, w));
    return s;
}

SweepResult run_sweep(const SweepOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::string> methods = resolve_methods(opt.methods);
    if (opt.sweep == Sweep::alpha && opt.methods.empty()) {
        std::erase_if(methods,
                      [](const std::string& m) { return dem::find_scheme(m)->order != 4; });
    }
    SweepResult r;
    r.sweep = opt.sweep;
    r.points = make_points(opt, methods, case_count(opt)); // budget checked before any solve
    r.cases = make_cases(opt);
    if (r.cases.size() != case_count(opt)) throw std::logic_error("danby: case_count is stale");
    const bool any_damped = std::any_of(r.cases.begin(), r.cases.end(),
                                        [](const Case& c) { return c.collision.damped(); });
    // Error floors: round-off (elastic, closed form), and ten times the
    // measured accuracy of the reference solver (damped).
    r.fit_floor_elastic = 1e-12;
    r.fit_ceiling = 0.1;
    if (any_damped) {
        r.reference_accuracy = reference_accuracy(opt.reference);
        r.fit_floor_damped = std::max(r.fit_floor_elastic, 10 * r.reference_accuracy);
    } else {
        r.fit_floor_damped = r.fit_floor_elastic;
    }
    run_points(r, opt);
    if (opt.sweep == Sweep::dt || opt.sweep == Sweep::alpha) {
        std::set<std::tuple<std::string, int, double>> seen;
        for (const Point& p : r.points)
            if (seen.insert({p.method, p.case_index, p.nfm}).second)
                r.fits.push_back(fit_series(r, p.method, p.case_index, p.nfm));
    }
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

std::vector<Case> standard_cases(const SweepOptions& opt) {
    SweepOptions o = opt;
    o.sweep = Sweep::dt;
    return make_cases(o);
}

void run_points(SweepResult& r, const SweepOptions& opt) {
    // Expensive points (high a, implicit) first: better load balance.
    std::vector<std::size_t> order(r.points.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t x, std::size_t y) { return r.points[x].a > r.points[y].a; });
    parallel_for(
        order.size(),
        [&](std::size_t i) {
            Point& p = r.points[order[i]];
            run_point(p, r.cases[p.case_index], opt.engine, opt.free_steps);
        },
        fmt::format("danby --sweep {}", to_string(opt.sweep)), opt.threads);
}

} // namespace demlab::studies::danby
