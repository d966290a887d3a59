// The box checks of a scene (`[scene] box`, `periodic`), once every body
// is known: a periodic axis holds the nearest image of every pair only when
// it is at least two largest diameters long, and every body starts inside
// the box (on a walled axis wholly, on a periodic axis with its centre in
// [min, max)).
#include "common/scene_detail.hpp"

#include <fmt/core.h>

#include <algorithm>

namespace demlab::scene_detail {

void check_box(const Draft& d) {
    const Scene& s = d.scene;
    if (!s.box || s.bodies.empty()) return;
    const Box& box = *s.box;
    constexpr const char* axis[] = {"x", "y", "z"};
    const auto largest =
        std::max_element(s.bodies.begin(), s.bodies.end(),
                         [](const Body& a, const Body& b) { return a.radius < b.radius; });
    const double need = 4 * largest->radius;
    for (int a = 0; a < s.dimension; ++a) {
        const double length = box.max[a] - box.min[a];
        if (box.periodic[static_cast<std::size_t>(a)] && length < need)
            fail(s.source, d.periodic_line,
                 fmt::format("[scene]: key 'periodic': axis {} is periodic with length {:g} m, "
                             "shorter than two largest diameters; expected at least {:g} m (4 "
                             "times the largest radius, {:g} m of body \"{}\"), so that a pair "
                             "meets only its nearest image",
                             axis[a], length, need, largest->radius, largest->id));
    }
    for (std::size_t i = 0; i < s.bodies.size(); ++i) {
        const Body& b = s.bodies[i];
        for (int a = 0; a < s.dimension; ++a) {
            const bool periodic = box.periodic[static_cast<std::size_t>(a)];
            const double lo = box.min[a], hi = box.max[a], x = b.x[a];
            const bool inside =
                periodic ? (x >= lo && x < hi) : (x - b.radius >= lo && x + b.radius <= hi);
            if (inside) continue;
            fail(s.source, d.body_line[i],
                 fmt::format(
                     "{}: key 'position': body \"{}\" is outside the box on axis {}: "
                     "centre {:g} m{}, box [{:g}, {:g}] m ([scene] box, line {}); expected {}",
                     d.body_context(i), b.id, axis[a], x,
                     periodic ? "" : fmt::format(" and radius {:g} m", b.radius), lo, hi,
                     d.box_line,
                     periodic ? "its centre in [min, max) on a periodic axis"
                              : "the whole body inside the box on a non-periodic axis"));
        }
    }
}

} // namespace demlab::scene_detail
