#include "reference/tangential_law.hpp"

#include <algorithm>
#include <cmath>

namespace demlab::reference::tangential {

double normal_force(const Law& law, double x, double v, double m) {
    return std::visit([&](const auto& l) { return l.force(x, v, m); }, law);
}

OnsetTrial at_onset(const Law& law, const Friction& fr, double m, double vn, double vt_abs,
                    double delta) {
    const double x = vn * delta;
    const double kt = fr.stiffness(x);
    const double trial = kt * vt_abs * delta + fr.damping * std::sqrt(m * kt) * vt_abs;
    return {trial, fr.mu * std::max(normal_force(law, x, vn, m), 0.0)};
}

double limit_rate(const Law& law, const Friction& fr, double x, double v, double xdd, double m,
                  double R) {
    x = std::max(x, 1e-30 * R);
    const double F = normal_force(law, x, v, m);
    const double Fn = std::max(F, 0.0);
    double dFn = 0;
    if (F > 0)
        dFn = std::visit(
            [&](const auto& l) { return l.dforce_dx(x, v, m) * v + l.dforce_dv(x, v, m) * xdd; },
            law);
    if (fr.model == Tangential::mindlin) {
        const double kt = fr.stiffness(x);
        const double dkt = fr.kt * v / (2 * std::sqrt(x));
        return fr.mu * (dFn * kt - Fn * dkt) / (kt * kt);
    }
    return fr.mu * dFn / fr.kt;
}

} // namespace demlab::reference::tangential
