// Derived values of a pair (pair_values.hpp).
#include "common/pair_values.hpp"

#include "common/geometry.hpp"
#include "common/scene.hpp"

namespace demlab {

PairValues pair_values(const Scene& scene, const PairKey& k) {
    const Body& A = scene.bodies.at(static_cast<std::size_t>(k.a));
    if (k.wall) return {A.mass, A.radius};
    const Body& B = scene.bodies.at(static_cast<std::size_t>(k.b));
    return {effective_mass(A.mass, B.mass), effective_radius(A.radius, B.radius)};
}

} // namespace demlab
