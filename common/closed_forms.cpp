// Closed-form single-contact results (closed_forms.hpp).
//
// Linear spring-dashpot m x'' + c x' + k x = 0, x(0) = 0, x'(0) = v0, with
// w = sqrt(k/m), zeta = c/(2 sqrt(m k)), g = zeta w:
//   under-damped (zeta < 1), wd = w sqrt(1 - zeta^2):
//     x = (v0/wd) e^{-g t} sin(wd t),  v = v0 e^{-g t} (cos wd t - (g/wd) sin wd t)
//   critical (zeta = 1):   x = v0 t e^{-w t},  v = v0 e^{-w t} (1 - w t)
//   over-damped (zeta > 1), W = w sqrt(zeta^2 - 1):
//     x = (v0/W) e^{-g t} sinh(W t),  v = v0 e^{-g t} (cosh W t - (g/W) sinh W t)
// End at zero overlap: x = 0 again at wd t = pi (zeta < 1 only; otherwise x
// stays > 0 for ever). End at zero force: k x + c v = 0 gives
//   under-damped: tan(wd t) = -2 zeta s/(1 - 2 zeta^2), s = sqrt(1 - zeta^2),
//     first root wd t = atan2(2 zeta s, 2 zeta^2 - 1) (= pi - atan2(2 zeta s,
//     1 - 2 zeta^2), written without the cancellation near zeta = 1);
//   critical: t = 2/w;  over-damped: tanh(W t) = 2 zeta S/(2 zeta^2 - 1),
//     S = sqrt(zeta^2 - 1) (the argument is < 1 for every zeta > 1).
// Restitution = |v(t_c)|/v0 from the solution above (Schwager & Poeschel
// 2007 give the same three regimes). The maximum overlap is where v = 0:
// sin, resp. sinh, of that phase is wd/w, resp. W/w, so in every regime
// x_max = (v0/w) e^{-g t_max}.
#include "common/closed_forms.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace demlab::closed_form {
namespace {
constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

struct Damping {
    double w;    // undamped angular frequency, 1/s
    double zeta; // damping ratio
};
Damping damping(double m, double k, double c) {
    return {std::sqrt(k / m), c / (2 * std::sqrt(m * k))};
}

// Time of the first v = 0 (maximum overlap).
double linear_t_max(const Damping& d) {
    if (d.zeta < 1) {
        double wd = d.w * std::sqrt(1 - d.zeta * d.zeta);
        return std::atan2(wd, d.zeta * d.w) / wd;
    }
    if (d.zeta == 1) return 1 / d.w;
    double W = d.w * std::sqrt(d.zeta * d.zeta - 1);
    return std::atanh(W / (d.zeta * d.w)) / W;
}

// v(t)/v0 of the linear law.
double linear_velocity_ratio(const Damping& d, double t) {
    double g = d.zeta * d.w;
    if (d.zeta < 1) {
        double wd = d.w * std::sqrt(1 - d.zeta * d.zeta);
        return std::exp(-g * t) * (std::cos(wd * t) - g / wd * std::sin(wd * t));
    }
    if (d.zeta == 1) return std::exp(-d.w * t) * (1 - d.w * t);
    double W = d.w * std::sqrt(d.zeta * d.zeta - 1);
    return std::exp(-g * t) * (std::cosh(W * t) - g / W * std::sinh(W * t));
}
} // namespace

double power_max_overlap(double m, double k, double alpha, double v) {
    return std::pow((alpha + 1) * m * v * v / (2 * k), 1 / (alpha + 1));
}

double power_collision_time(double m, double k, double alpha, double v) {
    double b = 1 / (alpha + 1);
    return 2 * power_max_overlap(m, k, alpha, v) / v * std::sqrt(pi) * std::tgamma(1 + b) /
           std::tgamma(0.5 + b);
}

double linear_duration(double m, double k, double c, EndRule end) {
    Damping d = damping(m, k, c);
    if (end == EndRule::overlap) {
        if (d.zeta >= 1) return inf;
        return pi / (d.w * std::sqrt(1 - d.zeta * d.zeta));
    }
    if (d.zeta < 1) {
        double s = std::sqrt(1 - d.zeta * d.zeta);
        return std::atan2(2 * d.zeta * s, 2 * d.zeta * d.zeta - 1) / (d.w * s);
    }
    if (d.zeta == 1) return 2 / d.w;
    double S = std::sqrt(d.zeta * d.zeta - 1);
    return std::atanh(2 * d.zeta * S / (2 * d.zeta * d.zeta - 1)) / (d.w * S);
}

double linear_restitution(double m, double k, double c, EndRule end) {
    Damping d = damping(m, k, c);
    if (end == EndRule::overlap) {
        if (d.zeta >= 1) return 0;
        return std::exp(-pi * d.zeta / std::sqrt(1 - d.zeta * d.zeta));
    }
    return std::abs(linear_velocity_ratio(d, linear_duration(m, k, c, end)));
}

double linear_max_overlap(double m, double k, double c, double v) {
    Damping d = damping(m, k, c);
    return v / d.w * std::exp(-d.zeta * d.w * linear_t_max(d));
}

double tsuji_restitution_claim(double a) {
    if (a * a >= 5) return 0;
    return std::exp(-pi * a / std::sqrt(5 - a * a));
}

double hertz_length(double m, double k, double v) {
    return std::pow(m * v * v / k, 0.4);
}

namespace {
// The elastic part of a law as (k, alpha); the linear law is exact instead.
template <class L>
double elastic_alpha(const L& l) {
    if constexpr (std::is_same_v<L, PowerLaw> || std::is_same_v<L, General> ||
                  std::is_same_v<L, Hertz>) {
        return l.alpha;
    } else {
        static_assert(std::is_same_v<L, Tsuji> || std::is_same_v<L, KuwabaraKono>,
                      "closed_forms.cpp: say what the new law's elastic exponent is");
        return 1.5;
    }
}
} // namespace

double estimated_collision_time(const Law& law, double m, double v) {
    return std::visit(
        [&](const auto& l) {
            using L = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<L, Linear>)
                return linear_duration(m, l.k, l.c, l.end);
            else
                return power_collision_time(m, l.k, elastic_alpha(l), v);
        },
        law);
}

double estimated_max_overlap(const Law& law, double m, double v) {
    return std::visit(
        [&](const auto& l) {
            using L = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<L, Linear>)
                return linear_max_overlap(m, l.k, l.c, v);
            else
                return power_max_overlap(m, l.k, elastic_alpha(l), v);
        },
        law);
}

} // namespace demlab::closed_form
