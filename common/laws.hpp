// Normal contact laws as small value types.
//
// Convention (physics.md): x is the overlap (> 0 in contact), v = dx/dt the
// overlap rate (> 0 while approaching), m the effective mass of the pair.
// The force F(x, v, m) is the repulsive normal force; the equation of the
// relative motion is m x'' = -F. Powers of x use sign-preserving extensions
// (spow) so that a solver evaluating slightly past a root never takes the
// pow of a negative number; F is continuous through x = 0.
#pragma once
#include "common/law_param.hpp"

#include <array>
#include <cmath>
#include <concepts>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace demlab {

/// When a contact episode ends: when the overlap returns to 0 (the usual
/// choice), or when the total normal force first returns to 0 (no attractive
/// force: the viscous term cannot pull the surfaces together).
enum class EndRule { overlap, force };

/// copysign(|x|^p, x): continuous, odd extension of x^p.
inline double spow(double x, double p) {
    return std::copysign(std::pow(std::abs(x), p), x);
}
/// spow(x, 1.5), spow(x, 0.25) and spow(x, 0.5) from square roots: the
/// fixed exponents of the Tsuji and Kuwabara-Kono laws, within an ulp of pow
/// (tests/common/test_laws.cpp) and much cheaper (docs/schemes.md gives the
/// cost per contact-step).
inline double spow15(double x) {
    const double a = std::abs(x);
    return std::copysign(a * std::sqrt(a), x);
}
inline double spow025(double x) {
    return std::copysign(std::sqrt(std::sqrt(std::abs(x))), x);
}
inline double spow05(double x) {
    return std::copysign(std::sqrt(std::abs(x)), x);
}

/// Linear spring-dashpot: F = k x + c v.
struct Linear {
    static constexpr std::string_view name = "linear";
    double k = 0;
    double c = 0;
    EndRule end = EndRule::overlap;
    static constexpr std::array params{
        Param<Linear>{
            .name = "k", .member = &Linear::k, .unit = "N/m", .description = "spring stiffness"},
        Param<Linear>{.name = "c",
                      .member = &Linear::c,
                      .unit = "N s/m",
                      .description = "dashpot coefficient",
                      .default_value = 0.0,
                      .positive = false,
                      .damping = true},
    };
    double force(double x, double v, double /*m*/) const { return k * x + c * v; }
    double elastic(double x) const { return k * x; }
    double energy(double x) const { return 0.5 * k * x * x; }
    double dforce_dx(double /*x*/, double /*v*/, double /*m*/) const { return k; }
    double dforce_dv(double /*x*/, double /*v*/, double /*m*/) const { return c; }
};

/// Power-law elastic: F = k x^alpha (alpha = 3/2: Hertz).
struct PowerLaw {
    static constexpr std::string_view name = "power";
    double k = 0;
    double alpha = 1.5;
    EndRule end = EndRule::overlap;
    static constexpr std::array params{
        Param<PowerLaw>{
            .name = "k", .member = &PowerLaw::k, .unit = "N/m^alpha", .description = "stiffness"},
        Param<PowerLaw>{.name = "alpha",
                        .member = &PowerLaw::alpha,
                        .unit = "1",
                        .description = "exponent of the overlap (1: linear spring, 1.5: Hertz)",
                        .default_value = 1.5},
    };
    double force(double x, double /*v*/, double /*m*/) const { return k * spow(x, alpha); }
    double elastic(double x) const { return k * spow(x, alpha); }
    double energy(double x) const { return k * std::pow(std::abs(x), alpha + 1) / (alpha + 1); }
    double dforce_dx(double x, double /*v*/, double /*m*/) const {
        return k * alpha * std::pow(std::abs(x), alpha - 1);
    }
    double dforce_dv(double, double, double) const { return 0; }
};

/// Hertz: F = k x^1.5, the power law with alpha fixed at 3/2. A type of its
/// own so that a contact written as "hertz" stays "hertz" (registry name,
/// table identity, golden cases); it evaluates exactly as PowerLaw{k, 1.5},
/// and the engine runs it in PowerLaw's kernel (kernel_law below), so it adds
/// no kernel instantiation.
struct Hertz {
    static constexpr std::string_view name = "hertz";
    static constexpr double alpha = 1.5;
    double k = 0;
    EndRule end = EndRule::overlap;
    static constexpr std::array params{
        Param<Hertz>{.name = "k",
                     .member = &Hertz::k,
                     .unit = "N/m^1.5",
                     .description = "Hertz stiffness (alpha fixed at 3/2)"},
    };
    PowerLaw power() const { return {k, alpha, end}; }
    double force(double x, double v, double m) const { return power().force(x, v, m); }
    double elastic(double x) const { return power().elastic(x); }
    double energy(double x) const { return power().energy(x); }
    double dforce_dx(double x, double v, double m) const { return power().dforce_dx(x, v, m); }
    double dforce_dv(double x, double v, double m) const { return power().dforce_dv(x, v, m); }
};

/// Tsuji et al. (1992), Zhang & Whiten eq. 17: F = k x^1.5 + a sqrt(m k) x^0.25 v.
struct Tsuji {
    static constexpr std::string_view name = "tsuji";
    double k = 0;
    double a = 0; // dimensionless damping
    EndRule end = EndRule::overlap;
    static constexpr std::array params{
        Param<Tsuji>{
            .name = "k", .member = &Tsuji::k, .unit = "N/m^1.5", .description = "Hertz stiffness"},
        Param<Tsuji>{.name = "a",
                     .member = &Tsuji::a,
                     .unit = "1",
                     .description = "dimensionless damping (multiplies sqrt(m k) x^0.25 v)",
                     .default_value = 0.0,
                     .positive = false,
                     .damping = true},
    };
    double force(double x, double v, double m) const {
        return k * spow15(x) + a * std::sqrt(m * k) * spow025(x) * v;
    }
    double elastic(double x) const { return k * spow15(x); }
    double energy(double x) const { return 0.4 * k * std::pow(std::abs(x), 2.5); }
    double dforce_dx(double x, double v, double m) const {
        double ax = std::abs(x);
        return 1.5 * k * std::sqrt(ax) +
               (ax > 0 ? 0.25 * a * std::sqrt(m * k) * std::pow(ax, -0.75) * v : 0.0);
    }
    double dforce_dv(double x, double, double m) const { return a * std::sqrt(m * k) * spow025(x); }
};

/// Kuwabara & Kono (1987), Danby eq. 20: F = k x^1.5 + c x^0.5 v.
struct KuwabaraKono {
    static constexpr std::string_view name = "kuwabara-kono";
    double k = 0;
    double c = 0;
    EndRule end = EndRule::overlap;
    static constexpr std::array params{
        Param<KuwabaraKono>{.name = "k",
                            .member = &KuwabaraKono::k,
                            .unit = "N/m^1.5",
                            .description = "Hertz stiffness"},
        Param<KuwabaraKono>{.name = "c",
                            .member = &KuwabaraKono::c,
                            .unit = "N s/m^1.5",
                            .description = "damping coefficient (multiplies x^0.5 v)",
                            .default_value = 0.0,
                            .positive = false,
                            .damping = true},
    };
    double force(double x, double v, double /*m*/) const {
        return k * spow15(x) + c * spow05(x) * v;
    }
    double elastic(double x) const { return k * spow15(x); }
    double energy(double x) const { return 0.4 * k * std::pow(std::abs(x), 2.5); }
    double dforce_dx(double x, double v, double /*m*/) const {
        double ax = std::abs(x);
        return 1.5 * k * std::sqrt(ax) + (ax > 0 ? 0.5 * c * v / std::sqrt(ax) : 0.0);
    }
    double dforce_dv(double x, double, double) const { return c * spow05(x); }
};

/// General power law (Danby eqs. 4-5): F = k x^alpha + c x^beta v^gamma.
struct General {
    static constexpr std::string_view name = "general";
    double k = 0;
    double alpha = 1.5;
    double c = 0;
    double beta = 0.5;
    double gamma = 1;
    EndRule end = EndRule::overlap;
    static constexpr std::array params{
        Param<General>{
            .name = "k", .member = &General::k, .unit = "N/m^alpha", .description = "stiffness"},
        Param<General>{.name = "alpha",
                       .member = &General::alpha,
                       .unit = "1",
                       .description = "exponent of the overlap in the elastic term",
                       .default_value = 1.5},
        Param<General>{.name = "c",
                       .member = &General::c,
                       .unit = "N s^gamma/m^(beta+gamma)",
                       .description = "damping coefficient",
                       .default_value = 0.0,
                       .positive = false,
                       .damping = true},
        Param<General>{.name = "beta",
                       .member = &General::beta,
                       .unit = "1",
                       .description = "exponent of the overlap in the damping term",
                       .default_value = 0.5,
                       .positive = false},
        Param<General>{.name = "gamma",
                       .member = &General::gamma,
                       .unit = "1",
                       .description = "exponent of the overlap rate in the damping term",
                       .default_value = 1.0},
    };
    double force(double x, double v, double /*m*/) const {
        return k * spow(x, alpha) + c * spow(x, beta) * spow(v, gamma);
    }
    double elastic(double x) const { return k * spow(x, alpha); }
    double energy(double x) const { return k * std::pow(std::abs(x), alpha + 1) / (alpha + 1); }
    double dforce_dx(double x, double v, double /*m*/) const {
        double ax = std::abs(x);
        double d = k * alpha * std::pow(ax, alpha - 1);
        if (ax > 0 && c != 0) d += c * beta * std::pow(ax, beta - 1) * spow(v, gamma);
        return d;
    }
    double dforce_dv(double x, double v, double /*m*/) const {
        return c * spow(x, beta) * gamma * std::pow(std::abs(v), gamma - 1);
    }
};

/// Every law. Resolve once per run with std::visit into a kernel templated
/// on the law: no virtual call in the per-contact loop.
using Law = std::variant<Linear, PowerLaw, Tsuji, KuwabaraKono, General, Hertz>;

template <class L>
concept ContactLaw = requires(const L& l, double x, double v, double m) {
    { l.force(x, v, m) } -> std::convertible_to<double>;
    { l.elastic(x) } -> std::convertible_to<double>;
    { l.energy(x) } -> std::convertible_to<double>;
    { l.dforce_dx(x, v, m) } -> std::convertible_to<double>;
    { l.dforce_dv(x, v, m) } -> std::convertible_to<double>;
    { l.end } -> std::convertible_to<EndRule>;
};

/// A law as its kernel evaluates it: the law itself, or for Hertz the
/// PowerLaw it equals. The engine's law packs hold kernel types only.
template <class L>
const L& kernel_law(const L& l) {
    return l;
}
inline PowerLaw kernel_law(const Hertz& l) {
    return l.power();
}
template <class L>
using kernel_law_t = std::decay_t<decltype(kernel_law(std::declval<const L&>()))>;

/// A law type with its parameter list as data (law_param.hpp).
template <class L>
concept DescribedLaw = ContactLaw<L> && requires {
    { L::name } -> std::convertible_to<std::string_view>;
    L::params;
} && check_params<L>();

template <class... Ls>
consteval bool all_described(const std::variant<Ls...>*) {
    return (DescribedLaw<Ls> && ...);
}
static_assert(all_described(static_cast<const Law*>(nullptr)),
              "every law type needs name, the ContactLaw functions and a params list naming "
              "each of its members (law_param.hpp: check_params)");

/// The registry name of the law ("hertz", "power", ...).
inline std::string_view law_name(const Law& law) {
    return std::visit([](const auto& l) { return std::string_view(l.name); }, law);
}
inline EndRule end_rule(const Law& law) {
    return std::visit([](const auto& l) { return l.end; }, law);
}
/// The damping parameter (the one marked damping in the law's params) is
/// set and non-zero.
inline bool is_damped(const Law& law) {
    return std::visit(
        [](const auto& l) {
            for (const auto& p : l.params)
                if (p.damping && l.*p.member != 0) return true;
            return false;
        },
        law);
}

} // namespace demlab
