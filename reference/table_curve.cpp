// The normalised single-contact solution (Zhang & Whiten 1998, section 4),
// generalised to every speed-free law (docs/table-method.md):
//   x'' + lambda x^beta x'^gamma + x^alpha = 0,  x(0) = 0, x'(0) = 1.
// 1. CVODE (Adams, rtol 1e-12) from onset with roots at the maximum
//    overlap (v = 0) and at the end (x = 0, or zero force for end rule
//    "force"): t_peak, t_end.
// 2. Samples: 64 equal intervals on [0, t_end], then every interval whose
//    Hermite midpoint value differs from the integrated midpoint state by
//    more than the target is halved (its midpoint becomes a sample), until
//    none does. The singular derivatives at onset and separation (x^(1/4)
//    for tsuji) make the refinement geometric there and nowhere else.
// 3. The phase angle (z = cos phase) must increase strictly over the
//    contact, at samples and midpoints; the lookup by z depends on it.
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "reference/table_builder.hpp"
#include "reference/table_ode.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

namespace demlab::reference {

namespace {

using table::Curve;
using table::NormalForm;

std::string describe_form(const NormalForm& f) {
    return fmt::format("normalised form x'' + {} x^{} v^{} + x^{} = 0, end rule '{}'", f.lambda,
                       f.beta, f.gamma, f.alpha, table::to_string(f.end));
}

std::vector<tables::Ode2::Root> curve_roots(const NormalForm& f) {
    std::vector<tables::Ode2::Root> r;
    r.push_back({[](double, double, double v) { return v; }, -1}); // maximum overlap
    if (f.end == EndRule::overlap)
        r.push_back({[](double, double x, double) { return x; }, -1});
    else
        r.push_back({[f](double, double x, double v) { return f.force(x, v); }, -1});
    return r;
}

struct Sample {
    double t, x, v;
};

double midpoint_error(const Curve& c, std::size_t i, const Sample& mid) {
    const table::CurveState s = table::curve_state(c, i, mid.t);
    return std::max(std::abs(s.x - mid.x), std::abs(s.v - mid.v));
}

} // namespace

Curve build_curve(const NormalForm& f, const CurveOptions& opt) {
    const auto start = std::chrono::steady_clock::now();
    const std::string label = opt.label.empty() ? describe_form(f) : opt.label;
    tables::Ode2 ode([f](double, double x, double v) { return -f.force(x, v); }, curve_roots(f),
                     opt.rtol, 1e-15, 1e-15, "the normalised curve of " + label);
    const double t_limit = opt.t_limit > 0
                               ? opt.t_limit
                               : 100 * closed_form::power_collision_time(1.0, 1.0, f.alpha, 1.0);

    Curve c;
    c.form = f;
    c.rtol = opt.rtol;
    // 1. Peak and end.
    ode.reset(0, 0, 1);
    double t_end = t_limit;
    for (;;) {
        const auto s = ode.advance(t_limit);
        if (s.root == 0) {
            c.t_peak = s.t;
            c.x_peak = s.y;
            continue;
        }
        if (s.root == 1) {
            t_end = s.t;
            c.ended = true;
        }
        break;
    }
    if (c.t_peak == 0)
        throw InputError(fmt::format("{}: the overlap never reaches a maximum before t* = {} "
                                     "(the table method needs a contact that turns back)",
                                     label, t_limit));

    // 2. Samples, refined where the interpolant misses the target.
    std::vector<double> times;
    const int n0 = 64;
    for (int i = 0; i <= n0; ++i)
        times.push_back(t_end * i / n0);
    auto integrate = [&](const std::vector<double>& ts) {
        std::vector<Sample> out;
        ode.reset(0, 0, 1);
        for (double t : ts) {
            auto s = ode.advance(t);
            while (s.root >= 0 && s.t < t) // roots at peak/end: carry on to the time asked
                s = ode.advance(t);
            out.push_back({t, s.y, s.w});
        }
        return out;
    };
    std::vector<Sample> samples = integrate(times);
    samples.front() = {0, 0, 1};
    auto set_samples = [&] {
        c.t.clear(), c.x.clear(), c.v.clear();
        for (const Sample& s : samples)
            c.t.push_back(s.t), c.x.push_back(s.x), c.v.push_back(s.v);
    };
    set_samples();
    std::vector<Sample> mids;
    for (int pass = 0;; ++pass) {
        std::vector<double> mt;
        for (std::size_t i = 0; i + 1 < samples.size(); ++i)
            mt.push_back(0.5 * (samples[i].t + samples[i + 1].t));
        mids = integrate(mt);
        std::vector<Sample> next;
        bool refined = false;
        double worst = 0;
        for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
            next.push_back(samples[i]);
            const double e = midpoint_error(c, i, mids[i]);
            worst = std::max(worst, e);
            if (e > opt.target_interp_error && pass < 60) {
                next.push_back(mids[i]);
                refined = true;
            }
        }
        next.push_back(samples.back());
        c.interp_error = worst;
        if (!refined) break;
        if (next.size() > 4'000'000)
            throw NumericalError(NumericalKind::table_build,
                                 fmt::format("{}: more than 4e6 samples needed for an "
                                             "interpolation error of {}",
                                             label, opt.target_interp_error));
        samples = std::move(next);
        set_samples();
    }
    // 3. Phase (z) strictly monotonic at samples and midpoints.
    c.z.clear();
    double prev = -1;
    for (std::size_t i = 0; i < samples.size(); ++i) {
        const double ph = f.phase(samples[i].x, samples[i].v);
        const double pm = i + 1 < samples.size() ? f.phase(mids[i].x, mids[i].v) : ph;
        if (!(ph > prev) || (i + 1 < samples.size() && !(pm > ph)))
            throw InputError(fmt::format(
                "{}: z = v/sqrt(v^2 + (k/m) x^{}) is not monotonic over the contact (it turns "
                "back near t* = {:.6g}, x* = {:.6g}, v* = {:.6g}): the table method's lookup by "
                "z needs it; the damping is too strong (attractive total force) for this "
                "method",
                label, f.alpha + 1, samples[i].t, samples[i].x, samples[i].v));
        prev = ph;
        c.z.push_back(f.z(samples[i].x, samples[i].v));
    }
    c.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return c;
}

Curve build_curve(const Law& law, double m_eff, const CurveOptions& opt) {
    const table::Normalisation n = table::normalise(law, m_eff);
    CurveOptions o = opt;
    if (o.label.empty()) {
        std::string params;
        for (const auto& [name, value] : table::identify(law, m_eff).params)
            params += fmt::format("{}{} = {}", params.empty() ? "" : ", ", name, value);
        o.label = fmt::format("law '{}' ({}, m_eff = {} kg; {})", law_name(law), params, m_eff,
                              describe_form(n.form));
    }
    return build_curve(n.form, o);
}

table::CurveFamily build_curve_family(const Law& law, double m_eff, double v_max, int nodes,
                                      const CurveOptions& opt) {
    const table::Normalisation n = table::normalise_family(law, m_eff);
    const std::string_view name = law_name(law);
    if (n.speed_free())
        throw InputError(fmt::format("contact law '{}': its normalised curve does not depend on "
                                     "the impact speed; one curve serves it, not a family",
                                     name));
    if (!(v_max > 0) || !std::isfinite(v_max))
        throw InputError(fmt::format("contact law '{}': a family of curves needs the largest "
                                     "impact speed it covers (--vmax), got {}",
                                     name, v_max));
    if (nodes < 4 || nodes > 4097)
        throw InputError(fmt::format("--lambda-nodes = {}: expected 4 to 4097 curves", nodes));
    table::CurveFamily f;
    f.exponent = n.exponent;
    f.lambda_unit = n.form.lambda;
    f.v_max = v_max;
    std::string params;
    for (const auto& [pn, value] : table::identify(law, m_eff).params)
        params += fmt::format("{}{} = {}", params.empty() ? "" : ", ", pn, value);
    for (int j = 0; j < nodes; ++j) {
        table::NormalForm form = n.form;
        form.lambda = f.lambda_max() * j / (nodes - 1);
        CurveOptions o = opt;
        if (o.label.empty())
            o.label = fmt::format("law '{}' ({}, m_eff = {} kg), family curve {} of {}: lambda = "
                                  "{:.6g}, an impact at {:.6g} m/s ({})",
                                  name, params, m_eff, j, nodes, form.lambda,
                                  std::pow(form.lambda / f.lambda_unit, 1 / f.exponent),
                                  describe_form(form));
        f.curves.push_back(build_curve(form, o));
    }
    return f;
}

double check_curve(const Curve& c, int probes, double rtol) {
    tables::Ode2 ode([f = c.form](double, double x, double v) { return -f.force(x, v); }, {}, rtol,
                     1e-15, 1e-15, "curve check");
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> u(0, c.t_end());
    std::vector<double> ts(static_cast<std::size_t>(probes));
    for (double& t : ts)
        t = u(rng);
    // Probes near onset and end too, where the solution is least smooth.
    for (int i = 0; i < probes / 10; ++i) {
        ts.push_back(c.t_end() * std::pow(10.0, -1 - 6.0 * i / (probes / 10)));
        ts.push_back(c.t_end() * (1 - std::pow(10.0, -1 - 6.0 * i / (probes / 10))));
    }
    std::sort(ts.begin(), ts.end());
    ode.reset(0, 0, 1);
    double worst = 0;
    for (double t : ts) {
        const auto s = ode.advance(t);
        const table::CurveState p = table::curve_state(c, t);
        worst = std::max({worst, std::abs(p.x - s.y), std::abs(p.v - s.w)});
    }
    return worst;
}

} // namespace demlab::reference
