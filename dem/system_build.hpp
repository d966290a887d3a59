// Building a System from a Scene: bodies reordered (free first), each
// declared pair placed in the list of its law type, end rule and geometry.
#pragma once
#include "dem/system.hpp"

#include <limits>
#include <stdexcept>
#include <type_traits>
#include <variant>

namespace demlab::dem {

namespace detail {
template <class L, class... Ls>
inline constexpr bool one_of = (std::is_same_v<L, Ls> || ...);

inline double inverse_mass(const Body& b) {
    return b.fixed() ? 0.0 : 1.0 / b.mass;
}
} // namespace detail

template <class... Ls>
System<Ls...> build_system(const Scene& scene, State& state) {
    System<Ls...> sys;
    const int n = static_cast<int>(scene.bodies.size());
    sys.n = n;
    sys.gravity = scene.gravity;
    std::vector<int> internal(static_cast<std::size_t>(n));
    for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < n; ++i)
            if (scene.bodies[static_cast<std::size_t>(i)].fixed() == (pass == 1)) {
                internal[static_cast<std::size_t>(i)] = static_cast<int>(sys.scene_index.size());
                sys.scene_index.push_back(i);
            }
    for (int i = 0; i < n; ++i)
        if (!scene.bodies[static_cast<std::size_t>(i)].fixed()) ++sys.nfree;
    state.x.resize(static_cast<std::size_t>(n));
    state.v.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
        const Body& b = scene.bodies[static_cast<std::size_t>(sys.scene_index[k])];
        sys.ids.push_back(b.id);
        state.x[static_cast<std::size_t>(k)] = b.x;
        // Fixed bodies are immovable (the reader and SceneBuilder reject a velocity).
        state.v[static_cast<std::size_t>(k)] = b.fixed() ? Vec3::Zero() : b.v;
    }
    sys.keys = declared_pairs(scene); // slot ci = Scene::contacts[ci]
    for (std::size_t ci = 0; ci < scene.contacts.size(); ++ci) {
        const Contact& c = scene.contacts[ci];
        const Body& A = scene.bodies.at(static_cast<std::size_t>(c.a));
        const int a = internal[static_cast<std::size_t>(c.a)];
        std::visit(
            [&](const auto& written) {
                const auto& law = kernel_law(written);
                using L = std::decay_t<decltype(law)>;
                if constexpr (!detail::one_of<L, Ls...>) {
                    throw std::logic_error("dem::build_system: law type not in the kernel");
                } else {
                    auto& lp = std::get<LawPairs<L>>(sys.pairs);
                    const int slot = static_cast<int>(ci);
                    const bool force_end = law.end == EndRule::force;
                    if (c.b_is_wall) {
                        const Wall& w = scene.walls.at(static_cast<std::size_t>(c.b));
                        const double hw2 = std::isinf(w.half_width)
                                               ? std::numeric_limits<double>::infinity()
                                               : w.half_width * w.half_width;
                        WallGeometry g{a,       A.radius, detail::inverse_mass(A),
                                       w.point, w.normal, hw2};
                        if (force_end)
                            lp.wall_force.items.push_back({law, c.m_eff, slot, g});
                        else
                            lp.wall_overlap.items.push_back({law, c.m_eff, slot, g});
                    } else {
                        const Body& B = scene.bodies.at(static_cast<std::size_t>(c.b));
                        SphereGeometry g{a,
                                         internal[static_cast<std::size_t>(c.b)],
                                         A.radius,
                                         B.radius,
                                         detail::inverse_mass(A),
                                         detail::inverse_mass(B)};
                        if (force_end)
                            lp.sphere_force.items.push_back({law, c.m_eff, slot, g});
                        else
                            lp.sphere_overlap.items.push_back({law, c.m_eff, slot, g});
                    }
                }
            },
            c.law);
    }
    return sys;
}

} // namespace demlab::dem
