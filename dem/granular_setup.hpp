// Setting up a many-body run: the bodies in memory order (free first, each
// part sorted along a Morton curve of its cells so that neighbours are near
// in memory), the contact rules as lookup tables by group, the walls, and
// the rebuild of the contact set from the neighbour search.
#pragma once
#include "common/scene.hpp"
#include "dem/body_names.hpp"
#include "dem/granular.hpp"
#include "dem/granular_system.hpp"
#include "dem/neighbour.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace demlab::dem {

inline constexpr std::uint8_t no_rule = 255;

/// Which rule covers a pair of body classes, and a body of a class against
/// a wall (no_rule: none). A body's class is its group, or, when a model
/// rule covers several materials (ContactRule::pairings), its group and
/// material (class_of: what Bodies::group holds); classes are stored
/// shifted by one (0: no group, no material).
struct RuleTables {
    int groups = 0;                          // classes: (Scene::groups.size() + 1) x slots
    int group_count = 0;                     // Scene::groups.size() + 1
    int slots = 1;                           // Scene::materials.size() + 1 with pairings, else 1
    std::vector<std::uint8_t> pair, wall;    // [ca * groups + cb], [w * groups + c]
    std::vector<int> body_rules, wall_rules; // Scene::rules indices, by table value
    // by table value: the rule's pairing (ContactRule::pairings index) the
    // value stands for, or -1 for the rule's own law and friction
    std::vector<int> body_pairing, wall_pairing;
    int class_of(const Body& b) const {
        return b.group + (slots > 1 ? group_count * (b.material + 1) : 0);
    }
    // Some rule's stiffness varies per pair (ContactRule::per_pair_radius):
    // the run's law is PerPairTsuji, and by table value whether a rule is
    // a model rule (its pairs scaled by sqrt(R*)) or not (by 1).
    bool per_pair = false;
    std::vector<std::uint8_t> body_model, wall_model;
    std::uint8_t of_pair(int ga, int gb) const {
        return pair[static_cast<std::size_t>((ga + 1) * groups + gb + 1)];
    }
    std::uint8_t of_wall(int w, int g) const {
        return wall[static_cast<std::size_t>(w * groups + g + 1)];
    }
};

/// Throws InputError when a rule's law cannot run here (mixed law types or
/// end rules, an uncalibrated target restitution, more than 254 rules and
/// material pairings).
RuleTables rule_tables(const Scene& scene);

/// Bodies in memory order, with positions wrapped into the periodic axes.
Bodies arrange_bodies(const Scene& scene);

Walls wall_arrays(const Scene& scene);

/// The skin: the option's, or 0.2 x the smallest radius.
double skin_of(const Scene& scene, const ManyOptions& opt);

/// Rebuilds the contact set from the neighbour search at the bodies'
/// positions: pairs and wall pairs a rule covers, their state carried over.
/// With threads > 1, also the threads' ownership of bodies and pairs
/// (index_layer).
void rebuild_contacts(const Scene& scene, const RuleTables& rules, NeighbourSearch& search,
                      const Bodies& B, double skin, ContactLayer& C, int threads);

/// With rules.per_pair: each pair's stiffness scale (PairSet::scale) from
/// the radii of its bodies, sqrt(R*) for a model rule (a wall: sqrt(r)),
/// else 1. Follows every new key array (rebuild_contacts, a loaded
/// checkpoint).
void pair_scales(const RuleTables& rules, const Bodies& B, ContactLayer& C);

/// Throws NumericalError naming the body, axis and time when a free body
/// has left a closed axis or its state is not finite; with `wrap`, also
/// wraps positions into the box on periodic axes (only at a list rebuild:
/// the list's periodic images refer to the positions it was built from).
void wrap_and_check(const Scene& scene, const BodyNames& names, Bodies& B, double t, bool wrap);

/// p wrapped into [lo, hi) (a periodic axis), for output.
double wrapped(double p, double lo, double hi);

} // namespace demlab::dem
