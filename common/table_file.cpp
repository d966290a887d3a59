// Normal forms of the laws and the identity of a table (table_file.hpp).
// The file reader and writer are in table_file_io.cpp.
#include "common/table_file.hpp"

#include "common/errors.hpp"
#include "common/law_registry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace demlab::table {

namespace {

void require(bool ok, std::string_view law, const std::string& what) {
    if (!ok) throw InputError(fmt::format("contact law '{}': {}", law, what));
}

// Exponent of v0 in the normalised damping of F = k x^alpha + c x^beta v^gamma:
// lambda = (c/m) v0^(gamma+beta-1) T^(beta+1), T = (m/(k v0^(alpha-1)))^(1/(alpha+1)).
double speed_exponent(double alpha, double beta, double gamma) {
    return gamma + beta - 1 - (beta + 1) * (alpha - 1) / (alpha + 1);
}

} // namespace

const char* to_string(EndRule e) {
    return e == EndRule::force ? "force" : "overlap";
}

Normalisation normalise_family(const Law& law, double m) {
    const std::string_view law_name = demlab::law_name(law);
    require(std::isfinite(m) && m > 0, law_name,
            fmt::format("the table method needs a finite effective mass > 0 (got {})", m));
    Normalisation n;
    // F = k x^alpha + c x^beta v^gamma: lambda at v0 = 1 m/s and its exponent.
    auto damped = [&](double k, double alpha, double c, double beta, double gamma, EndRule end) {
        const double e = speed_exponent(alpha, beta, gamma);
        n.exponent = std::abs(e) > 1e-12 && c != 0 ? e : 0.0; // undamped: speed-free
        n.form = {alpha, beta, gamma, c / m * std::pow(m / k, (beta + 1) / (alpha + 1)), end};
    };
    std::visit(
        [&](const auto& l) {
            using L = std::decay_t<decltype(l)>;
            require(std::isfinite(l.k) && l.k > 0, law_name, "stiffness k must be > 0");
            n.k_over_m = l.k / m;
            n.form.end = l.end;
            if constexpr (std::is_same_v<L, Linear>) {
                n.form = {1.0, 0.0, 1.0, l.c / std::sqrt(m * l.k), l.end};
            } else if constexpr (std::is_same_v<L, PowerLaw> || std::is_same_v<L, Hertz>) {
                n.form = {l.alpha, 0.0, 1.0, 0.0, l.end};
            } else if constexpr (std::is_same_v<L, Tsuji>) {
                n.form = {1.5, 0.25, 1.0, l.a, l.end};
            } else if constexpr (std::is_same_v<L, KuwabaraKono>) {
                damped(l.k, 1.5, l.c, 0.5, 1.0, l.end); // e = 1/5
            } else {
                static_assert(std::is_same_v<L, General>);
                if (l.c == 0) {
                    n.form = {l.alpha, 0.0, 1.0, 0.0, l.end};
                    return;
                }
                damped(l.k, l.alpha, l.c, l.beta, l.gamma, l.end);
                if (n.exponent < 0)
                    throw InputError(fmt::format(
                        "contact law '{}' (alpha = {}, beta = {}, gamma = {}) is not supported "
                        "by the table method: its normalised damping is proportional to v0^{:.6g}"
                        " (impact speed), a negative power, so lambda grows without bound as "
                        "the impact speed falls and no finite family of normalised curves "
                        "covers slow impacts (the family serves gamma + beta - 1 >= (beta + "
                        "1)(alpha - 1)/(alpha + 1), as kuwabara-kono (1.5, 0.5, 1))",
                        law_name, l.alpha, l.beta, l.gamma, n.exponent));
            }
        },
        law);
    require(n.form.alpha > 0, law_name, "elastic exponent alpha must be > 0");
    require(n.form.lambda >= 0, law_name, "damping must be >= 0");
    return n;
}

Normalisation normalise(const Law& law, double m) {
    const Normalisation n = normalise_family(law, m);
    if (!n.speed_free())
        throw InputError(fmt::format(
            "contact law '{}' is not supported here by the table method: its normalised "
            "damping lambda = {:.6g} v0^{:.6g} depends on the impact speed v0, so no single "
            "normalised curve serves every impact (a family of curves over lambda is needed)",
            demlab::law_name(law), n.form.lambda, n.exponent));
    return n;
}

Identity identify(const Law& law, double m_eff) {
    Identity id;
    id.law = std::string(law_name(law));
    for (const auto& [name, value] : law_params(law))
        id.params.emplace_back(std::string(name), value);
    id.end = end_rule(law);
    id.m_eff = m_eff;
    return id;
}

namespace {
// Parameters are written with round-trip precision, so equality is the
// test; the small relative slack only forgives a value typed in another
// form (4e1 vs 40.0 is exact anyway).
bool same(double a, double b) {
    return a == b || std::abs(a - b) <= 1e-12 * std::abs(b);
}
} // namespace

std::string mismatch(const Identity& have, const Identity& want) {
    std::string out;
    auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
    if (have.law != want.law) {
        add(fmt::format("law: table '{}', scene '{}'", have.law, want.law));
    } else {
        for (const auto& [name, value] : want.params) {
            bool found = false;
            for (const auto& [hn, hv] : have.params)
                if (hn == name) {
                    found = true;
                    if (!same(hv, value))
                        add(fmt::format("parameter {}: table {}, scene {}", name, hv, value));
                }
            if (!found) add(fmt::format("parameter {}: missing from the table", name));
        }
    }
    if (have.end != want.end)
        add(fmt::format("end rule: table '{}', scene '{}'", to_string(have.end),
                        to_string(want.end)));
    if (!same(have.m_eff, want.m_eff))
        add(fmt::format("effective mass: table {} kg, scene {} kg", have.m_eff, want.m_eff));
    return out;
}

std::size_t curve_segment(const Curve& c, double t) {
    const auto it = std::upper_bound(c.t.begin(), c.t.end(), t);
    const auto i = static_cast<std::size_t>(it - c.t.begin());
    return std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, c.t.size() - 2);
}

CurveState curve_state(const Curve& c, std::size_t i, double t) {
    return curve_state(c, i, t, [&](std::size_t k) { return -c.form.force(c.x[k], c.v[k]); });
}

CurveState curve_state(const Curve& c, double t) {
    return curve_state(c, curve_segment(c, t), t);
}

CurveSamples derive_samples(const Curve& c) {
    CurveSamples s;
    s.phase.reserve(c.t.size());
    s.lift.reserve(c.t.size());
    s.acc.reserve(c.t.size());
    for (std::size_t i = 0; i < c.t.size(); ++i) {
        s.phase.push_back(c.form.phase(c.x[i], c.v[i]));
        s.lift.push_back(std::pow(std::max(c.x[i], 0.0), 0.5 * (c.form.alpha + 1)));
        s.acc.push_back(-c.form.force(c.x[i], c.v[i]));
    }
    return s;
}

const CurveSamples& SampleCache::derive(const Curve& c) const {
    Slot& s = *slot_;
    const std::lock_guard<std::mutex> lock(s.m);
    if (!s.ready.load(std::memory_order_relaxed)) {
        s.samples = derive_samples(c);
        s.ready.store(true, std::memory_order_release);
    }
    return s.samples;
}

} // namespace demlab::table
