// Single collisions and engine runs that never throw for the engine's own
// failures (studies/stability.hpp).
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/geometry.hpp"
#include "common/scene_builder.hpp"
#include "dem/engine.hpp"
#include "reference/table_cache.hpp"
#include "studies/stability.hpp"
#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <numbers>

namespace demlab::studies::stability {

double effective_mass(const Collision& c) {
    if (c.mass_ratio == 0) return c.m;
    return demlab::effective_mass(c.m,
                                  std::isinf(c.mass_ratio) ? infinite_mass : c.mass_ratio * c.m);
}

double collision_time(const Collision& c) {
    // Linear: the undamped t_c = pi/omega, so that a = pi/(omega dt) at any damping.
    if (const auto* l = std::get_if<Linear>(&c.law))
        return std::numbers::pi * std::sqrt(effective_mass(c) / l->k);
    return closed_form::estimated_collision_time(c.law, effective_mass(c), c.speed);
}

Scene collision_scene(const Collision& c) {
    const double tc = collision_time(c);
    const double t_i = 1.3183 * tc; // no simple fraction of t_c: N_FM varies with a
    SceneBuilder s(c.name, 2);
    s.source("stability collision '" + c.name + "'").end_time(t_i + 3 * tc).sample_dt(t_i + 3 * tc);
    const Vec3 v(0, -c.speed, 0);
    if (c.mass_ratio == 0) {
        s.body("A", c.m, c.radius, Vec3(0, c.radius + c.speed * t_i, 0), v)
            .wall("W", Vec3::Zero())
            .contact("A", "W", c.law);
    } else {
        s.body("A", c.m, c.radius, Vec3(0, 2 * c.radius + c.speed * t_i, 0), v)
            .body("B", std::isinf(c.mass_ratio) ? infinite_mass : c.mass_ratio * c.m, c.radius,
                  Vec3::Zero())
            .contact("A", "B", c.law);
    }
    return s.build();
}

Exact collision_exact(const Collision& c) {
    const double m = effective_mass(c);
    Exact e;
    // As the kernel sees it: hertz is the power law with alpha = 1.5.
    const Law law = std::visit([](const auto& l) -> Law { return kernel_law(l); }, c.law);
    if (const auto* l = std::get_if<Linear>(&law)) {
        e.restitution = closed_form::linear_restitution(m, l->k, l->c, l->end);
        e.duration = closed_form::linear_duration(m, l->k, l->c, l->end);
        e.max_overlap = closed_form::linear_max_overlap(m, l->k, l->c, c.speed);
    } else if (const auto* p = std::get_if<PowerLaw>(&law)) {
        e.restitution = 1;
        e.duration = closed_form::power_collision_time(m, p->k, p->alpha, c.speed);
        e.max_overlap = closed_form::power_max_overlap(m, p->k, p->alpha, c.speed);
    } else if (const auto* t = std::get_if<Tsuji>(&law)) {
        if (t->end == EndRule::overlap) e.restitution = closed_form::tsuji_restitution_claim(t->a);
    }
    return e;
}

bool outputs_finite(const Result& r) {
    const Trajectory& tr = r.trajectory;
    for (double t : tr.t)
        if (!std::isfinite(t)) return false;
    for (std::size_t i = 0; i < tr.x.size(); ++i)
        if (!tr.x[i].allFinite() || !tr.v[i].allFinite()) return false;
    for (const Episode& e : r.episodes) {
        for (double q : {e.onset, e.max_overlap, e.t_max_overlap, e.impact_speed})
            if (!std::isfinite(q)) return false;
        const bool open = std::isnan(e.separation);
        for (double q : {e.separation, e.rebound_speed})
            if (std::isinf(q) || (!open && std::isnan(q))) return false;
        // restitution: NaN also for a contact at rest at t = 0 (no impact)
        if (std::isinf(e.restitution) || (!open && e.impact_speed > 0 && std::isnan(e.restitution)))
            return false;
    }
    for (const Event& e : r.events)
        if (!std::isfinite(e.t)) return false;
    return std::isfinite(r.cost.wall_s);
}

std::vector<std::string> all_methods() {
    std::vector<std::string> out;
    for (const auto& s : dem::schemes())
        out.emplace_back(s.name);
    for (const auto& s : dem::table_schemes())
        out.emplace_back(s.name);
    return out;
}

Outcome run_scene(const Scene& scene, const std::string& method, double dt, Result* out,
                  const std::function<void(const Vec3& x, const Vec3& v, double t)>& observe) {
    Outcome o;
    static_cast<PointOutcome&>(o) = run_guarded([&](PointOutcome& po) {
        dem::Options eo;
        eo.method = method;
        eo.dt = dt;
        eo.blow_up = dem::BlowUpCheck::mark; // mapped, not refused
        eo.max_steps = max_count;            // the study sets its own step counts
        {
            reference::TablePlan plan;
            plan.use_cache = false;
            plan.verbose = false;
            plan.accuracy = 1e-4; // motion tables: seconds per build (1e-5 by default)
            eo.tables = tables_for(scene, method, dt, plan);
        }
        Result r = observe
                       ? dem::run(scene, eo,
                                  [&](const dem::StepView& st) { observe(st.x[0], st.v[0], st.t); })
                       : dem::run(scene, eo);
        o.steps = r.cost.steps;
        o.wall_s = r.cost.wall_s;
        o.episodes = static_cast<int>(r.episodes.size());
        o.finite = outputs_finite(r);
        o.unstable = r.unstable;
        if (!o.finite) po.fail(PointStatus::non_finite, "an output is NaN or infinite");
        if (!r.episodes.empty()) {
            o.max_overlap = r.episodes[0].max_overlap;
            o.duration = r.episodes[0].duration();
        }
        if (out) *out = std::move(r);
    });
    return o;
}

Outcome run_collision(const Collision& c, const std::string& method, double a) {
    const Scene s = collision_scene(c);
    Result r;
    Outcome o = run_scene(s, method, collision_time(c) / a, &r);
    if (!o.ok()) return o;
    const Trajectory& tr = r.trajectory;
    const std::size_t last = tr.samples() - 1;
    Vec3 vr = tr.vel(last, 0);
    if (c.mass_ratio != 0) vr -= tr.vel(last, 1);
    o.restitution = vr.y() / c.speed;
    // Ended: the last episode closed (with end = "force" the bodies may
    // still overlap geometrically while apart, so no gap test).
    if (r.episodes.empty() || std::isnan(r.episodes.back().separation)) {
        o.fail(PointStatus::no_separation,
               fmt::format("{} at a = {:g}: the contact of A had not ended at the end of "
                           "the run, t = {:.6g} s",
                           method, a, s.end_time));
    }
    return o;
}

} // namespace demlab::studies::stability
