// Restitution calibration: a contact given a target restitution gets the
// damping parameter for which the single-contact problem at the
// calibration speed rebounds with that restitution.
//
// The calibration speed is the scene's impact_speed when given, otherwise
// the normal speed of the pair's first impact in the run itself: the run
// stops at that onset (nothing before it depends on the pair's damping),
// calibrates, replaces the law and goes on. A target pair that never
// touches is calibrated at 1 m/s so that the scene stays complete.
#include "reference/calibrate.hpp"

#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "common/scene_builder.hpp"
#include "reference/run.hpp"

#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace demlab::reference {
namespace detail {

namespace {
constexpr double eps = std::numeric_limits<double>::epsilon();

Law undamped(const Law& law) {
    return damping_of(law) ? with_damping(law, 0.0) : law;
}

// Brent's method (zeroin) for f(b) = 0 with f(a) f(b) <= 0.
template <class F>
double brent(F&& f, double a, double b, double fa, double fb, double tol, int* evals) {
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; ++it) {
        if ((fb > 0) == (fc > 0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (std::abs(fc) < std::abs(fb)) {
            a = b, b = c, c = a;
            fa = fb, fb = fc, fc = fa;
        }
        const double tol1 = 2 * eps * std::abs(b) + 0.5 * tol;
        const double m = 0.5 * (c - b);
        if (std::abs(m) <= tol1 || fb == 0) return b;
        if (std::abs(e) >= tol1 && std::abs(fa) > std::abs(fb)) {
            const double s = fb / fa;
            double p, q;
            if (a == c) {
                p = 2 * m * s;
                q = 1 - s;
            } else {
                const double r = fb / fc;
                q = fa / fc;
                p = s * (2 * m * q * (q - r) - (b - a) * (r - 1));
                q = (q - 1) * (r - 1) * (s - 1);
            }
            if (p > 0)
                q = -q;
            else
                p = -p;
            if (2 * p < std::min(3 * m * q - std::abs(tol1 * q), std::abs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = e = m;
            }
        } else {
            d = e = m;
        }
        a = b;
        fa = fb;
        b += std::abs(d) > tol1 ? d : (m > 0 ? tol1 : -tol1);
        fb = f(b);
        ++*evals;
    }
    return b;
}
} // namespace

SingleContact single_contact(const Law& law, double m, double v, const Options& opt) {
    const Law elastic = undamped(law);
    const double tc = closed_form::estimated_collision_time(elastic, m, v);
    const double R = 4 * closed_form::estimated_max_overlap(elastic, m, v);
    const Scene s = SceneBuilder("single-contact", 2)
                        .source("(calibration)")
                        .end_time(200 * tc)
                        .sample_dt(200 * tc)
                        // touching the wall: the onset is at t = 0
                        .body("p", m, R, Vec3(0, R, 0), Vec3(0, -v, 0))
                        .wall("wall", Vec3::Zero())
                        .contact("p", "wall", law)
                        .build();
    Hooks hooks;
    hooks.stop_at_first_separation = true;
    Options o = opt;
    o.sample_dt = 0;
    const Result r = integrate(s, o, hooks);
    if (r.episodes.empty())
        throw NumericalError(NumericalKind::missing_contact,
                             "single-contact problem: no contact at t = 0 (internal error)");
    const Episode& e = r.episodes.front();
    SingleContact out;
    out.max_overlap = e.max_overlap;
    out.t_max_overlap = e.t_max_overlap;
    out.cost = r.cost;
    if (std::isnan(e.separation)) {
        out.restitution = 0;
        out.duration = std::numeric_limits<double>::infinity();
    } else {
        out.restitution = e.restitution;
        out.duration = e.duration();
    }
    return out;
}

Damping calibrate_damping(const Law& law, double m, double v, double target, const Options& opt) {
    if (!damping_of(law))
        throw InputError("restitution calibration: the law has no damping parameter");
    if (!(target > 0 && target <= 1))
        throw InputError(fmt::format("restitution calibration: target {} not in (0, 1]", target));
    Damping out;
    if (target == 1) return {0.0, 1.0, 0};
    auto f = [&](double p) {
        ++out.iterations;
        return single_contact(with_damping(law, p), m, v, opt).restitution - target;
    };
    // First guess: the damping whose term at the elastic maximum overlap L
    // and speed v, read as a linear dashpot, gives the linear law's damping
    // ratio for this restitution.
    const Law elastic = undamped(law);
    const double L = closed_form::estimated_max_overlap(elastic, m, v);
    const double Fe = std::visit([&](const auto& l) { return l.elastic(L); }, elastic);
    const double Fd =
        std::visit([&](const auto& l) { return l.force(L, v, m); }, with_damping(law, 1.0)) - Fe;
    const double lne = std::log(target);
    const double zeta = -lne / std::sqrt(std::numbers::pi * std::numbers::pi + lne * lne);
    double lo = 0, flo = 1 - target;
    double hi = 2 * zeta * std::sqrt(m * Fe / L) * v / Fd;
    double fhi = f(hi);
    for (int k = 0; fhi > 0; ++k) {
        if (k == 60)
            throw NumericalError(
                NumericalKind::calibration,
                fmt::format(
                    "restitution calibration: no damping reaches restitution {} (last tried {})",
                    target, hi));
        lo = hi, flo = fhi;
        hi *= 4;
        fhi = f(hi);
    }
    out.value = brent(f, lo, hi, flo, fhi, 4 * eps * hi, &out.iterations);
    out.achieved = single_contact(with_damping(law, out.value), m, v, opt).restitution;
    ++out.iterations;
    return out;
}

Calibrator::Calibrator(Scene& s, const Options& o)
    : scene(s), opt(o), pending(s.contacts.size(), 0) {
    for (std::size_t i = 0; i < s.contacts.size(); ++i) {
        const Contact& c = s.contacts[i];
        if (!c.target_restitution) continue;
        if (c.calibration_speed)
            apply(static_cast<int>(i), *c.calibration_speed, "scene");
        else
            pending[i] = 1;
    }
}

Law Calibrator::apply(int i, double speed, const char* source) {
    Contact& c = scene.contacts[i];
    const Damping d = calibrate_damping(c.law, c.m_eff, speed, *c.target_restitution, opt);
    apply_calibration(scene, i, d.value);
    done.push_back({i, *c.target_restitution, speed, d.value, d.achieved, source, d.iterations});
    pending[i] = 0;
    return c.law;
}

bool Calibrator::any_pending() const {
    for (char p : pending)
        if (p) return true;
    return false;
}

Hooks Calibrator::hooks() {
    Hooks h;
    if (!any_pending()) return h;
    h.on_onset = [this](Model& model, int pair, double, double speed) {
        if (pending[pair] && speed > 0) model.set_law(pair, apply(pair, speed, "first impact"));
    };
    return h;
}

void Calibrator::finish() {
    for (std::size_t i = 0; i < pending.size(); ++i)
        if (pending[i]) apply(static_cast<int>(i), 1.0, "default");
}

bool has_targets(const Scene& scene) {
    for (const Contact& c : scene.contacts)
        if (c.target_restitution) return true;
    return false;
}

} // namespace detail

void apply_calibration(Scene& scene, int contact, double damping) {
    Contact& c = scene.contacts.at(static_cast<std::size_t>(contact));
    c.law = with_damping(c.law, damping);
}

Scene with_calibration(const Scene& scene, const std::vector<std::pair<int, double>>& damping) {
    Scene s = scene;
    for (const auto& [contact, value] : damping)
        apply_calibration(s, contact, value);
    return s;
}

Scene calibrate(const Scene& scene, const Options& opt, std::vector<Calibration>* report) {
    Scene out = scene;
    if (!detail::has_targets(scene)) return out;
    detail::Calibrator cal(out, opt);
    if (cal.any_pending()) {
        Scene run = out; // the run's own copy: the hook updates `out`
        detail::Hooks h = cal.hooks();
        h.done = [&cal] { return !cal.any_pending(); };
        detail::integrate(run, opt, h);
    }
    cal.finish();
    if (report) *report = cal.done;
    return out;
}

} // namespace demlab::reference
