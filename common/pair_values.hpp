// The values a pair derives from its bodies, computed here and only here:
// the scene reader's resolution stores them in each Contact (m_eff, r_eff),
// and scenes built in code get them the same way (scene_builder.hpp).
#pragma once
#include "common/pair_key.hpp"

namespace demlab {

struct Scene;

struct PairValues {
    double m_eff = 0; // effective mass, kg: ma mb / (ma + mb); against a wall or a
                      // fixed body, the movable body's mass
    double r_eff = 0; // effective radius, m: ra rb / (ra + rb); against a wall, ra
};

/// From Scene::bodies (and walls) of the pair k (geometry.hpp's harmonic_pair).
PairValues pair_values(const Scene& scene, const PairKey& k);

} // namespace demlab
