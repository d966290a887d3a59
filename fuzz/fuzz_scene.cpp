// libFuzzer target: the scene reader either returns a valid Scene or throws
// InputError. Anything else (a crash, another exception, a sanitizer
// report) is a bug, and so is an accepted scene that is not usable: a
// non-finite, zero or subnormal size, mass or derived value, a wall normal
// that is not a unit vector, a name that is not one safe path component, or
// friction, material or rotation values outside what the reader promises.
#include "common/errors.hpp"
#include "common/scene.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <variant>

namespace {
// A positive value the solvers can divide by: finite and not subnormal.
bool usable(double x) {
    return std::isnormal(x) && x > 0;
}

// The tangential half as the engine reads it: finite coefficients >= 0, a
// usable stiffness whenever there is friction, rolling only with friction.
bool usable(const demlab::Friction& f) {
    const auto non_negative = [](double x) { return std::isfinite(x) && x >= 0; };
    if (!non_negative(f.mu) || !non_negative(f.damping) || !non_negative(f.rolling_mu))
        return false;
    if (f.active() && !usable(f.kt)) return false;
    return f.rolling_mu == 0 || f.active();
}

// A law derived from materials: tsuji with a usable k and a finite a >= 0.
bool usable_model(const demlab::Law& law, const demlab::Friction& f,
                  const std::optional<demlab::HertzMindlin>& m) {
    if (!m) return true;
    const auto* t = std::get_if<demlab::Tsuji>(&law);
    return t && usable(t->k) && std::isfinite(t->a) && t->a >= 0 && usable(f.kt) &&
           usable(m->r_eff) && usable(m->pairing.e_star) && usable(m->pairing.g_star);
}

// The reader's rule, restated independently (docs/scene-format.md).
bool safe_name(const std::string& s) {
    if (s.empty() || s.size() > 100 || s[0] == '.') return false;
    for (char c : s)
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-' || c == '.'))
            return false;
    return true;
}
} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        // fills within what the fuzzer's 2 GB RSS limit holds (the default
        // budget is half of the machine's memory)
        demlab::Scene s = demlab::parse_scene(text, "fuzz.toml", 256e6);
        if (!usable(s.end_time) || !usable(s.sample_dt) || !s.gravity.allFinite()) std::abort();
        if (s.dimension != 2 && s.dimension != 3) std::abort();
        if (!safe_name(s.name)) std::abort();
        for (const auto& b : s.bodies)
            if (!usable(b.radius) || !(usable(b.mass) || b.fixed()) || !b.x.allFinite() ||
                !b.v.allFinite())
                std::abort();
        for (const auto& w : s.walls)
            if (!w.point.allFinite() || !(std::abs(w.normal.norm() - 1) < 1e-12) ||
                !(w.half_width > 0))
                std::abort();
        for (const auto& c : s.contacts)
            if (!usable(c.m_eff) || !usable(c.r_eff) || !usable(c.friction) ||
                !usable_model(c.law, c.friction, c.model))
                std::abort();
        for (const auto& r : s.rules) {
            if (!usable(r.friction) || !usable_model(r.law, r.friction, r.model)) std::abort();
            if ((r.per_pair_radius || !r.pairings.empty()) && !r.model) std::abort();
            for (const auto& p : r.pairings) // each material pair of a model rule
                if (!usable_model(p.normal(demlab::EndRule::overlap), p.tangential(), p))
                    std::abort();
        }
        // materials: in range where referenced, constants as the reader promises
        const auto materials = static_cast<int>(s.materials.size());
        for (const auto& m : s.materials)
            if (!usable(m.youngs_modulus) || !(m.poisson_ratio > -1 && m.poisson_ratio < 0.5) ||
                !(m.restitution > 0 && m.restitution <= 1) || !std::isfinite(m.friction) ||
                !(m.friction >= 0) || !std::isfinite(m.rolling_friction) ||
                !(m.rolling_friction >= 0) || (m.rolling_friction > 0 && !(m.friction > 0)) ||
                !(std::isnan(m.density) || usable(m.density)))
                std::abort();
        for (const auto& b : s.bodies)
            if (b.material < -1 || b.material >= materials || !b.w.allFinite() ||
                (b.fixed() && b.w != demlab::Vec3::Zero()) ||
                (s.dimension == 2 && (b.w.x() != 0 || b.w.y() != 0)))
                std::abort();
        for (const auto& w : s.walls)
            if (w.material < -1 || w.material >= materials) std::abort();
        // many bodies: indices in range, rules only when detected, bodies in the box
        const auto groups = static_cast<int>(s.groups.size());
        for (const auto& b : s.bodies)
            if (b.group < -1 || b.group >= groups) std::abort();
        if (!s.detected && !s.rules.empty()) std::abort();
        if (s.detected && !s.contacts.empty()) std::abort();
        for (const auto& r : s.rules)
            if (r.group_a < -1 || r.group_a >= groups || r.group_b < -1 || r.group_b >= groups ||
                (r.kind == demlab::ContactRule::Kind::bodies_with_wall &&
                 (r.wall < 0 || r.wall >= static_cast<int>(s.walls.size()))))
                std::abort();
        if (s.box)
            for (const auto& b : s.bodies)
                for (int a = 0; a < s.dimension; ++a)
                    if (!(b.x[a] >= s.box->min[a] && b.x[a] <= s.box->max[a])) std::abort();
    } catch (const demlab::InputError&) {
    }
    return 0;
}
