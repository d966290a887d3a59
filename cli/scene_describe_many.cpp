// `demlab scene check` for the many-body parts of a scene: the box, the
// bodies summed up (counts, radius and mass ranges, per group), and each
// detected contact rule with its law and a collision-time estimate for a
// typical pair.
#include "cli/scene_describe.hpp"
#include "common/closed_forms.hpp"
#include "common/law_registry.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace demlab::cli {
namespace {

constexpr const char* axis_name[] = {"x", "y", "z"};

std::string box_text(const Box& b, int dim) {
    std::string s, periodic;
    for (int a = 0; a < dim; ++a) {
        s += fmt::format("{}{} in [{:g}, {:g}]", a ? ", " : "", axis_name[a], b.min[a], b.max[a]);
        if (b.periodic[static_cast<std::size_t>(a)])
            periodic += (periodic.empty() ? "" : ", ") + std::string(axis_name[a]);
    }
    return fmt::format("{} m; periodic axes: {}", s, periodic.empty() ? "none" : periodic);
}

std::string side(const Scene& s, int g) {
    return g < 0 ? "any body" : fmt::format("group \"{}\"", s.groups[static_cast<std::size_t>(g)]);
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

// An impact speed to estimate collision times at: the largest body speed
// plus a free fall across the box (or the bodies' extent) along gravity.
double speed_estimate(const Scene& s) {
    double v = 0;
    Vec3 lo = s.bodies[0].x, hi = lo;
    for (const Body& b : s.bodies) {
        v = std::max(v, b.v.norm());
        lo = lo.cwiseMin(b.x), hi = hi.cwiseMax(b.x);
    }
    if (s.box) lo = s.box->min, hi = s.box->max;
    const double g = s.gravity.norm();
    if (g > 0) v += std::sqrt(2 * g * std::abs((hi - lo).dot(s.gravity / g)));
    return v;
}

void describe_rule(const Scene& s, const ContactRule& r, double m_typ, double v) {
    const LawInfo& info = law_info(r.law);
    const bool wall = r.kind == ContactRule::Kind::bodies_with_wall;
    std::string params;
    for (std::size_t i = 0; i < info.params.size(); ++i) {
        const ParamSpec& p = info.params[i];
        params += params.empty() ? "" : ", ";
        if (p.damping && r.target_restitution)
            params += fmt::format("{} to be calibrated", p.name);
        else
            params += fmt::format("{} = {:g}{}{}", p.name, info.get(r.law, i),
                                  p.unit == "1" ? "" : " ", p.unit == "1" ? "" : p.unit);
    }
    fmt::print("  {}\n    {}: {} ({}), {}; ends at zero {}\n", r.where,
               wall ? fmt::format("{} with wall \"{}\"", side(s, r.group_a),
                                  s.walls[static_cast<std::size_t>(r.wall)].id)
                    : fmt::format("{} with {}", side(s, r.group_a), side(s, r.group_b)),
               info.name, info.formula, params,
               end_rule(r.law) == EndRule::overlap ? "overlap" : "force");
    describe_friction(s, r.friction, r.model);
    if (r.per_pair_radius)
        fmt::print("    several radii: k and kt above are for R* = {:.10g} m; each pair takes "
                   "k = 4/3 E* sqrt(R*) and kt = 8 G* sqrt(R*) at its own R* (verlet, se)\n",
                   r.model->r_eff);
    if (!r.pairings.empty()) {
        fmt::print("    several materials: one law per material pair (verlet, se), above the "
                   "first; all {}:\n",
                   r.pairings.size());
        for (const HertzMindlin& p : r.pairings)
            describe_friction(s, p.tangential(), p);
    }
    if (r.target_restitution)
        fmt::print("    restitution target {:g} (one calibration serves every pair)\n",
                   *r.target_restitution);
    if (const auto* l = std::get_if<Tsuji>(&r.law);
        l && !r.target_restitution && r.pairings.empty())
        fmt::print("    restitution {:.6g} for every pair (closed form exp(-pi a/sqrt(5 - a^2)))\n",
                   closed_form::tsuji_restitution_claim(l->a));
    if (!(m_typ > 0)) return;
    const double m_eff = wall ? m_typ : m_typ / 2;
    const double speed = v > 0 ? v : 1.0;
    const double tc = closed_form::estimated_collision_time(r.law, m_eff, speed);
    if (!std::isfinite(tc)) return;
    fmt::print("    collision time {:.3g} s for bodies of the median mass {:g} kg at {:.3g} m/s "
               "({}; the elastic part alone)\n",
               tc, m_typ, speed,
               v == 0                 ? "no speed estimate"
               : s.gravity.norm() > 0 ? "the largest body speed plus a free fall across the box"
                                      : "the largest body speed");
    fmt::print("    steps for 10 / 50 / 200 steps per collision: dt = {:.3g} / {:.3g} / {:.3g} s\n",
               tc / 10, tc / 50, tc / 200);
}

} // namespace

void describe_box(const Scene& s) {
    if (s.box) fmt::print("  box: {}\n", box_text(*s.box, s.dimension));
}

void describe_body_summary(const Scene& s) {
    std::vector<double> masses;
    double r_lo = s.bodies[0].radius, r_hi = r_lo;
    std::size_t fixed = 0;
    std::vector<std::size_t> per_group(s.groups.size() + 1, 0); // last: no group
    for (const Body& b : s.bodies) {
        r_lo = std::min(r_lo, b.radius), r_hi = std::max(r_hi, b.radius);
        if (b.fixed())
            ++fixed;
        else
            masses.push_back(b.mass);
        ++per_group[b.group < 0 ? s.groups.size() : static_cast<std::size_t>(b.group)];
    }
    const auto [m_lo, m_hi] = std::minmax_element(masses.begin(), masses.end());
    fmt::print("bodies ({}; {} immovable): radius {:g} to {:g} m{}{}\n", s.bodies.size(), fixed,
               r_lo, r_hi,
               masses.empty() ? std::string() : fmt::format(", mass {:g} to {:g} kg", *m_lo, *m_hi),
               s.bodies.size() > listed_bodies_max ? " (not listed one by one)" : "");
    fmt::print("groups ({}):", s.groups.size());
    for (std::size_t g = 0; g < s.groups.size(); ++g)
        fmt::print(" {} ({} bodies){}", s.groups[g], per_group[g],
                   g + 1 < s.groups.size() ? "," : "");
    if (per_group.back() > 0) fmt::print("; without a group: {} bodies", per_group.back());
    fmt::print("\n");
}

void describe_rules(const Scene& s) {
    std::vector<double> masses;
    for (const Body& b : s.bodies)
        if (!b.fixed()) masses.push_back(b.mass);
    const double v = speed_estimate(s);
    const double m_typ = median(masses);
    fmt::print("contact rules ({}; pairs found by neighbour search):\n", s.rules.size());
    for (const ContactRule& r : s.rules)
        describe_rule(s, r, m_typ, v);
}

} // namespace demlab::cli
