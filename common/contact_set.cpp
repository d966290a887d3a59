// The declared pairs of a scene as contact-set keys (contact_set.hpp).
#include "common/contact_set.hpp"

#include "common/scene.hpp"

namespace demlab {

std::vector<PairKey> declared_pairs(const Scene& scene) {
    std::vector<PairKey> out;
    out.reserve(scene.contacts.size());
    for (const Contact& c : scene.contacts)
        out.push_back(c.key());
    return out;
}

int contact_index(const Scene& scene, const PairKey& k) {
    for (std::size_t i = 0; i < scene.contacts.size(); ++i)
        if (scene.contacts[i].key() == k) return static_cast<int>(i);
    return -1;
}

} // namespace demlab
