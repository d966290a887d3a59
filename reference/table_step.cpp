// One step of the contact-only relative normal motion, by CVODE: the
// entries of the motion table (reference/table_builder.hpp).
//
// The unknowns are the deviations from free motion, y = x - x0 - v0 t and
// w = v - v0, so the tolerances apply to the increments themselves (a step
// of t_c/500 changes x by far less than x's own size). Onset inside the
// step is exact free flight to x = 0 followed by the contact; the end of
// the contact (x = 0, or zero force for end rule "force") is a CVODE root,
// after which the motion is free again.
#include "common/errors.hpp"
#include "reference/table_builder.hpp"
#include "reference/table_ode.hpp"

#include <fmt/core.h>

#include <cmath>

namespace demlab::reference {

struct StepIntegrator::Impl {
    std::function<double(double, double)> force; // F(x, v) / m
    EndRule end;
    double x0 = 0, v0 = 0; // state at the start of the contact part
    double atol_w;
    tables::Ode2 ode;
    Impl(std::function<double(double, double)> f, EndRule e, double rtol, double aw,
         const std::string& what)
        : force(std::move(f)), end(e), atol_w(aw),
          ode([this](double t, double y, double w) { return -force(x0 + v0 * t + y, v0 + w); },
              {{[this](double t, double y, double w) {
                    const double x = x0 + v0 * t + y;
                    return end == EndRule::overlap ? x : force(x, v0 + w);
                },
                -1}},
              rtol, aw, aw, what) {}
};

StepIntegrator::StepIntegrator(const Law& law, double m_eff, double rtol, double dv_scale) {
    auto f = std::visit(
        [m_eff](const auto& l) -> std::function<double(double, double)> {
            return [l, m_eff](double x, double v) { return l.force(x, v, m_eff) / m_eff; };
        },
        law);
    impl_ =
        std::make_unique<Impl>(std::move(f), end_rule(law), rtol, 1e-3 * rtol * dv_scale,
                               fmt::format("a one-step table entry of law '{}'", law_name(law)));
}

StepIntegrator::~StepIntegrator() = default;

StepResult StepIntegrator::step(double x, double v, double h) {
    Impl& p = *impl_;
    double t0 = 0; // time at which the contact part starts
    if (x <= 0) {
        if (v <= 0 || x + v * h <= 0) return {};
        t0 = -x / v; // free flight to onset
    } else if (p.end == EndRule::force && v < 0 && p.force(x, v) <= 0) {
        return {{}, true}; // already apart (the force would pull): ended before the step
    }
    ++count_;
    p.x0 = std::max(x, 0.0);
    p.v0 = v;
    const double hc = h - t0; // time in contact (at most)
    p.ode.reset(0, 0, 0, p.atol_w * hc, p.atol_w);
    tables::Ode2::State s = p.ode.advance(hc);
    const bool ended = s.root == 0;
    if (ended) {
        // The contact ended (CVODE reports crossings only, so the zero of
        // the end function at onset is not one): free motion for the rest.
        s.y += s.w * (hc - s.t);
    }
    // Back to the whole step: the deviation from free motion over [0, h]
    // equals the deviation over the contact part (the flight before onset
    // is free motion itself).
    return {{s.w, s.y}, ended};
}

} // namespace demlab::reference
