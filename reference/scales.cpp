#include "reference/scales.hpp"

#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "reference/table_cache.hpp"

#include <fmt/core.h>

#include <cmath>

namespace demlab::reference {

void check_scales(const Scene& scene) {
    for (const Contact& c : scene.contacts) {
        const double v = speed_bound(scene, c);
        if (!(v > 0)) continue; // nothing can bring the pair together
        const Body& a = scene.bodies[static_cast<std::size_t>(c.a)];
        const double R =
            c.b_is_wall ? a.radius : a.radius + scene.bodies[static_cast<std::size_t>(c.b)].radius;
        const std::string name = a.id + "-" + scene.id_b(c);
        // Estimates of the undamped law (closed_forms): exact for elastic
        // laws; damping shortens neither the time nor the overlap by orders.
        const double tc = closed_form::estimated_collision_time(c.law, c.m_eff, v);
        const double xm = closed_form::estimated_max_overlap(c.law, c.m_eff, v);
        const std::string basis = fmt::format(
            "closed-form estimate for law {} with effective mass {:.6g} kg at the pair's impact "
            "speed bound {:.6g} m/s",
            law_name(c.law), c.m_eff, v);
        const double t_min = min_collision_time_ratio * scene.end_time;
        if (!(tc >= t_min))
            throw NumericalError(fmt::format(
                "contact {}: its collision time, about {:.3g} s ({}), is below {:.0e} x end_time "
                "= {:.3g} s, the shortest contact the reference solver resolves in double "
                "precision (CVODE locates roots to 100 eps x the time, up to {:.2g} s here); "
                "nothing was integrated (rescale the scene's units, or shorten end_time) at t = 0 "
                "s (before integrating)",
                name, tc, basis, min_collision_time_ratio, t_min,
                100 * 2.220446049250313e-16 * scene.end_time));
        const double x_min = min_overlap_ratio * R;
        if (!(xm >= x_min))
            throw NumericalError(fmt::format(
                "contact {}: its maximum overlap, about {:.3g} m ({}), is below {:.0e} x the "
                "contact's radius sum {:.6g} m = {:.3g} m, the smallest overlap the reference "
                "solver resolves in double precision (overlaps within 8 eps x that radius are "
                "taken as 0); nothing was integrated (rescale the scene's units) at t = 0 s "
                "(before integrating)",
                name, xm, basis, min_overlap_ratio, R, x_min));
    }
}

} // namespace demlab::reference
