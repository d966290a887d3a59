// A scene: plain data, read from a TOML file and validated (scene_reader), or
// built in code through the same resolution (scene_builder.hpp).
// SI units throughout: m, kg, s, N. 2-D scenes keep z = 0.
#pragma once
#include "common/friction.hpp"
#include "common/laws.hpp"
#include "common/material.hpp"
#include "common/pair_key.hpp"
#include "common/vec.hpp"

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace demlab {

inline constexpr double infinite_mass = std::numeric_limits<double>::infinity();

/// A sphere (a disc in 2-D). Immovable bodies have mass = infinite_mass.
struct Body {
    std::string id;
    double mass = 0;   // kg (given, or density * volume); inf when fixed
    double radius = 0; // m
    Vec3 x = Vec3::Zero();
    Vec3 v = Vec3::Zero();
    Vec3 w = Vec3::Zero(); // angular velocity, rad/s (2-D: about z, w.z())
    int group = -1;        // index into Scene::groups; -1: none ([[body]] without a group)
    int material = -1;     // index into Scene::materials; -1: none
    bool fixed() const { return mass == infinite_mass; }
};

/// A plane wall: the points p with (p - point) . normal = 0; bodies are on
/// the side the (unit) normal points to. Walls are immovable. half_width
/// limits the wall to points within that distance of `point` in the plane.
struct Wall {
    std::string id;
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::UnitY(); // unit length
    double half_width = std::numeric_limits<double>::infinity();
    int material = -1; // index into Scene::materials; -1: none
};

/// A pair that may touch, with its law. `b` indexes bodies, or walls when
/// b_is_wall. When target_restitution is set the law's damping parameter is
/// a placeholder until the reference solver calibrates it. With `model` set
/// (`model = "hertz-mindlin"`), law and friction were derived from the two
/// materials and model says from what.
struct Contact {
    int a = 0;
    int b = 0;
    bool b_is_wall = false;
    Law law;           // its registry name: law_name(law)
    Friction friction; // the tangential half (frictionless by default)
    std::optional<double> target_restitution{};
    std::optional<double> calibration_speed{}; // impact speed the target refers to
    double m_eff = 0;                          // effective mass of the pair, kg
    double r_eff = 0;                          // effective radius of the pair, m
    std::optional<HertzMindlin> model{};       // derived from materials (material.hpp)
    PairKey key() const { return {a, b, b_is_wall}; }
};

/// The domain of a many-body scene (`[scene] box`, `periodic`): an
/// axis-aligned box; on a periodic axis a body leaving one face enters at
/// the other and pairs interact through the nearest image. A non-periodic
/// axis needs walls to hold the bodies in: a body leaving it is a numerical
/// failure.
struct Box {
    Vec3 min = Vec3::Zero();
    Vec3 max = Vec3::Zero();
    std::array<bool, 3> periodic{false, false, false};
    bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
};

/// A contact rule resolved by detection rather than expanded into pairs
/// (scenes with `[[fill]]` blocks): every pair of bodies of the given groups
/// that comes within range, or every body near one wall, with one law.
struct ContactRule {
    enum class Kind { body_pairs, bodies_with_wall };
    Kind kind = Kind::body_pairs;
    int group_a = -1; // Scene::groups index of one side; -1: any body
    int group_b = -1; // of the other side (body_pairs only); -1: any body
    int wall = -1;    // Scene::walls index (bodies_with_wall)
    Law law;
    Friction friction;
    std::optional<double> target_restitution{};
    std::optional<double> calibration_speed{};
    /// Derived from materials (`model = "hertz-mindlin"`): every pair the
    /// rule covers has the one material pair stored here, and (unless
    /// per_pair_radius) the one R* stored here, so law and friction hold for
    /// each of them (scene_material.cpp).
    std::optional<HertzMindlin> model{};
    /// With `model`: the rule covers bodies of several radii, so its pairs
    /// differ in R*. law, friction and model->r_eff are then those of one
    /// pair (the first body found on each side; for a rule over all pairs,
    /// the first body twice); each pair's stiffnesses are the
    /// model's at its own R*, k = 4/3 E* sqrt(R*) and kt = 8 G* sqrt(R*),
    /// which the many-body engine's splitting schemes compute per pair
    /// (docs/friction.md, "Polydisperse materials"); every other solver
    /// refuses such a rule (per_pair_refusal).
    bool per_pair_radius = false;
    /// With `model`, when a side of the rule holds bodies of several
    /// materials: every material pair the rule covers (each with R* =
    /// model->r_eff), from which the many-body engine runs one law and
    /// friction per material pair (dem/granular_setup.cpp, rule_tables);
    /// empty when the rule covers one material pair (then `model` is it).
    std::vector<HertzMindlin> pairings{};
    std::string where; // how messages name it: "FILE:LINE: [[contact]] rule \"...\""
    /// True when the rule covers bodies of groups ga and gb (either way round).
    bool covers(int ga, int gb) const {
        const auto in = [](int want, int g) { return want < 0 || want == g; };
        return (in(group_a, ga) && in(group_b, gb)) || (in(group_a, gb) && in(group_b, ga));
    }
};

struct Scene {
    std::string name;   // from [scene] name, or the file stem
    std::string source; // file path as given (for messages)
    std::string hash;   // hex digest of the file contents (staleness checks)
    int dimension = 3;
    double end_time = 0;  // s
    double sample_dt = 0; // s, output sample interval
    Vec3 gravity = Vec3::Zero();
    std::vector<Body> bodies;
    std::vector<Wall> walls;
    std::vector<Contact> contacts;
    // Many bodies (design.md, "Many bodies"). A scene with `[[fill]]` blocks
    // has `detected` set: its contacts are all rules that stay rules (a
    // neighbour search finds the pairs) and `contacts` is empty.
    std::optional<Box> box;
    std::vector<std::string> groups; // group names, referenced by Body::group
    std::vector<ContactRule> rules;  // detected rules (only when `detected`)
    std::vector<Material> materials; // [[material]] tables, referenced by Body/Wall::material
    bool detected = false;

    /// Some contact or rule has friction (mu > 0): bodies rotate.
    bool frictional() const {
        for (const Contact& c : contacts)
            if (c.friction.active()) return true;
        for (const ContactRule& r : rules) {
            if (r.friction.active()) return true;
            for (const HertzMindlin& p : r.pairings)
                if (p.pairing.friction > 0) return true;
        }
        return false;
    }

    /// The first rule whose parameters vary per pair (per_pair_radius, or
    /// several material pairs), or null.
    const ContactRule* per_pair_rule() const {
        for (const ContactRule& r : rules)
            if (r.per_pair_radius || !r.pairings.empty()) return &r;
        return nullptr;
    }

    const std::string& id_b(const Contact& c) const { return id_b(c.key()); }
    const std::string& id_a(const PairKey& k) const {
        return bodies[static_cast<std::size_t>(k.a)].id;
    }
    const std::string& id_b(const PairKey& k) const {
        return k.wall ? walls[static_cast<std::size_t>(k.b)].id
                      : bodies[static_cast<std::size_t>(k.b)].id;
    }
    /// "A-B", how messages and golden figures name a pair.
    std::string pair_name(const PairKey& k) const { return id_a(k) + "-" + id_b(k); }
};

/// Empty, or why `what` (a solver or method, as the message names it)
/// cannot run the scene: it has a rule whose parameters vary per pair
/// (ContactRule::per_pair_radius, ContactRule::pairings), which only the
/// many-body engine's splitting schemes serve.
std::string per_pair_refusal(const Scene& scene, std::string_view what);

/// Reads and validates a scene file; throws InputError naming file, line,
/// key and what was expected. `max_memory_bytes` bounds the estimated
/// memory of the [[fill]] bodies (0: the default budget, half of the
/// machine's memory).
Scene read_scene(const std::string& path, double max_memory_bytes = 0);
/// Same, from text (`source` is used in messages).
Scene parse_scene(const std::string& text, const std::string& source, double max_memory_bytes = 0);

} // namespace demlab
