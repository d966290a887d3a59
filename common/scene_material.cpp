// Materials in a scene file (design.md, "Friction and rotation";
// docs/scene-format.md, "Materials"): the [[material]] and [[material_pair]]
// tables, `material = "id"` references, and the law and friction that a
// [[contact]] with model = "hertz-mindlin" derives from the two materials
// of each pair (common/material.hpp: LIGGGHTS' hertz/tangential history).
#include "common/geometry.hpp"
#include "common/scene_table.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <set>

namespace demlab::scene_detail {
namespace {

constexpr std::array<std::string_view, 7> material_keys = {
    "id",          "youngs_modulus", "poisson_ratio",   "density",
    "restitution", "friction",       "rolling_friction"};
constexpr std::array<std::string_view, 4> material_pair_keys = {"materials", "restitution",
                                                                "friction", "rolling_friction"};

const std::string restitution_rule = "a number in (0, 1]";
const std::string friction_rule = "a number >= 0 (Coulomb coefficient)";
const std::string rolling_rule = "a number >= 0 (rolling resistance coefficient)";

std::optional<double> restitution_of(const Reader& r) {
    std::optional<double> e = r.number("restitution", restitution_rule);
    if (!e) return e;
    if (!(*e <= 1)) r.bad("restitution", restitution_rule);
    r.check_positive("restitution", *e, restitution_rule);
    return e;
}
std::optional<double> non_negative(const Reader& r, std::string_view key, const std::string& rule) {
    std::optional<double> x = r.number(key, rule);
    if (x && !(*x >= 0)) r.bad(key, rule);
    return x;
}

std::string material_ids(const Scene& s) {
    std::string out;
    for (const Material& m : s.materials)
        out += (out.empty() ? "" : ", ") + m.id;
    return out.empty() ? "none: the scene has no [[material]] table" : out;
}

int find_material(const Scene& s, const std::string& id) {
    for (std::size_t i = 0; i < s.materials.size(); ++i)
        if (s.materials[i].id == id) return static_cast<int>(i);
    return -1;
}

// A material id named by `key` of table r: its index, or an error.
int resolve_material(const Reader& r, std::string_view key, const std::string& id, const Scene& s) {
    const int m = find_material(s, id);
    if (m >= 0) return m;
    std::vector<std::string_view> names;
    for (const Material& x : s.materials)
        names.push_back(x.id);
    const std::string guess = closest(id, names);
    r.fail_at(key,
              fmt::format("unknown material \"{}\"{}; expected the id of a [[material]] "
                          "table (materials: {})",
                          id, guess.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", guess),
                          material_ids(s)));
}

void read_material(const std::string& source, const toml::table& t, std::size_t index,
                   Draft& draft) {
    auto id = t["id"].value_exact<std::string>();
    Reader r(source, t,
             id ? fmt::format("[[material]] \"{}\"", *id)
                : fmt::format("[[material]] #{}", index + 1));
    r.allow_only(material_keys);
    Material m;
    m.id = r.id();
    if (const int first = find_material(draft.scene, m.id); first >= 0)
        r.fail_at("id", fmt::format("duplicate material id \"{}\" (first on line {}); expected "
                                    "ids unique among materials",
                                    m.id, draft.material_line[static_cast<std::size_t>(first)]));
    m.youngs_modulus = r.positive("youngs_modulus", "Pa");
    const std::string nu_rule = "a number in (-1, 0.5) (Poisson's ratio)";
    std::optional<double> nu = r.number("poisson_ratio", nu_rule);
    if (!nu) r.missing("poisson_ratio", nu_rule);
    if (!(*nu > -1 && *nu < 0.5)) r.bad("poisson_ratio", nu_rule);
    m.poisson_ratio = *nu;
    if (r.has("density")) m.density = r.positive("density", "kg/m^3");
    std::optional<double> e = restitution_of(r);
    if (!e)
        r.missing("restitution", restitution_rule + " (it sets the normal and tangential "
                                                    "damping of a hertz-mindlin contact)");
    m.restitution = *e;
    std::optional<double> mu = non_negative(r, "friction", friction_rule);
    if (!mu) r.missing("friction", friction_rule + "; 0 for a frictionless material");
    m.friction = *mu;
    m.rolling_friction = non_negative(r, "rolling_friction", rolling_rule).value_or(0.0);
    if (m.rolling_friction > 0 && !(m.friction > 0))
        r.fail_at("rolling_friction",
                  fmt::format("rolling resistance needs friction; expected friction > 0 (line "
                              "{}), got friction = {}",
                              r.line("friction"), m.friction));
    draft.scene.materials.push_back(m);
    draft.material_line.push_back(r.line());
}

void read_material_pair(const std::string& source, const toml::table& t, std::size_t index,
                        Draft& draft) {
    const Scene& s = draft.scene;
    Reader r(source, t, fmt::format("[[material_pair]] #{}", index + 1));
    r.allow_only(material_pair_keys);
    const std::string expected = "an array of two different material ids, e.g. [\"glass\", "
                                 "\"steel\"]";
    const toml::node* n = r.find("materials");
    if (!n) r.missing("materials", expected);
    const toml::array* a = n->as_array();
    if (!a || a->size() != 2 || !(*a)[0].is_string() || !(*a)[1].is_string())
        r.bad("materials", expected);
    const std::string ida = *(*a)[0].value<std::string>(), idb = *(*a)[1].value<std::string>();
    Reader named(source, t, fmt::format("[[material_pair]] {}-{}", ida, idb));
    MaterialPairDecl p;
    p.line = r.line();
    p.a = resolve_material(named, "materials", ida, s);
    p.b = resolve_material(named, "materials", idb, s);
    if (p.a == p.b)
        named.fail_at("materials",
                      fmt::format("a pair of material \"{}\" with itself (its own table gives its "
                                  "values); expected {}",
                                  ida, expected));
    if (p.a > p.b) std::swap(p.a, p.b);
    for (const MaterialPairDecl& q : draft.material_pairs)
        if (q.a == p.a && q.b == p.b)
            named.fail_at("materials",
                          fmt::format("materials \"{}\" and \"{}\" paired twice (first on line "
                                      "{}); expected each pair once",
                                      ida, idb, q.line));
    p.restitution = restitution_of(named);
    p.friction = non_negative(named, "friction", friction_rule);
    p.rolling_friction = non_negative(named, "rolling_friction", rolling_rule);
    if (!p.restitution && !p.friction && !p.rolling_friction)
        named.missing("restitution",
                      "at least one of 'restitution', 'friction' or 'rolling_friction'");
    draft.material_pairs.push_back(p);
    const MaterialPairing m = material_pairing(draft, p.a, p.b);
    if (m.rolling_friction > 0 && !(m.friction > 0))
        named.fail_at("rolling_friction",
                      fmt::format("rolling resistance {} needs friction, but the pair's friction "
                                  "is 0; expected friction > 0 for the pair",
                                  m.rolling_friction));
}

// How a message names the material side of body i or wall w.
std::string side_name(const Draft& d, int i, bool wall) {
    const auto u = static_cast<std::size_t>(i);
    return wall
               ? fmt::format("wall \"{}\" ([[wall]], line {})", d.scene.walls[u].id, d.wall_line[u])
               : fmt::format("body \"{}\" ({}, line {})", d.scene.bodies[u].id, d.body_context(u),
                             d.body_line[u]);
}

// The material of body i or wall w, which a model contact needs.
int needed_material(const Draft& d, const ContactDecl& c, int i, bool wall) {
    const auto u = static_cast<std::size_t>(i);
    const int m = wall ? d.scene.walls[u].material : d.scene.bodies[u].material;
    if (m >= 0) return m;
    fail(d.scene.source, c.model_line,
         fmt::format("{}: key 'model': model = \"{}\" derives the contact from the materials of "
                     "both sides, but {} has no 'material'; expected material = \"ID\" there "
                     "(materials: {}), or give 'law' and its parameters here",
                     c.context, c.model, side_name(d, i, wall), material_ids(d.scene)));
}

HertzMindlin derived(const Draft& d, const ContactDecl& c, int ma, int mb, double r_eff) {
    HertzMindlin hm{material_pairing(d, ma, mb), r_eff};
    const Tsuji n = hm.normal(c.end);
    const Friction f = hm.tangential();
    if (!std::isnormal(n.k) || !std::isnormal(f.kt))
        fail(d.scene.source, c.model_line,
             fmt::format("{}: key 'model': materials \"{}\" and \"{}\" with R* = {} m give "
                         "E* = {} Pa, G* = {} Pa, k = 4/3 E* sqrt(R*) = {} N/m^1.5 and kt = 8 G* "
                         "sqrt(R*) = {} N/m^1.5; expected finite, normal doubles",
                         c.context, d.scene.materials[static_cast<std::size_t>(ma)].id,
                         d.scene.materials[static_cast<std::size_t>(mb)].id, r_eff,
                         hm.pairing.e_star, hm.pairing.g_star, n.k, f.kt));
    return hm;
}

} // namespace

void read_materials(const std::string& source, const toml::table& root, Draft& draft) {
    auto materials = tables(source, root, "material");
    for (std::size_t i = 0; i < materials.size(); ++i)
        read_material(source, *materials[i], i, draft);
    auto pairs = tables(source, root, "material_pair");
    for (std::size_t i = 0; i < pairs.size(); ++i)
        read_material_pair(source, *pairs[i], i, draft);
}

int material_of(const Reader& r, const Draft& draft) {
    auto id = r.name("material");
    return id ? resolve_material(r, "material", *id, draft.scene) : -1;
}

MaterialPairing material_pairing(const Draft& draft, int a, int b) {
    const Material& A = draft.scene.materials[static_cast<std::size_t>(a)];
    const Material& B = draft.scene.materials[static_cast<std::size_t>(b)];
    MaterialPairing p;
    p.material_a = a;
    p.material_b = b;
    p.e_star = combined_youngs(A, B);
    p.g_star = combined_shear(A, B);
    p.restitution = std::min(A.restitution, B.restitution);
    p.friction = std::min(A.friction, B.friction);
    p.rolling_friction = std::min(A.rolling_friction, B.rolling_friction);
    for (const MaterialPairDecl& q : draft.material_pairs)
        if (q.a == std::min(a, b) && q.b == std::max(a, b)) {
            p.restitution = q.restitution.value_or(p.restitution);
            p.friction = q.friction.value_or(p.friction);
            p.rolling_friction = q.rolling_friction.value_or(p.rolling_friction);
        }
    return p;
}

void derive_contact_model(const Draft& draft, const ContactDecl& c, Contact& out) {
    const int ma = needed_material(draft, c, out.a, false);
    const int mb = needed_material(draft, c, out.b, out.b_is_wall);
    const HertzMindlin hm = derived(draft, c, ma, mb, out.r_eff);
    out.law = hm.normal(c.end);
    out.friction = hm.tangential();
    out.model = hm;
}

void derive_rule_model(const Draft& draft, const ContactDecl& c, ContactRule& out) {
    const Scene& s = draft.scene;
    const bool wall = out.kind == ContactRule::Kind::bodies_with_wall;
    // The first body of each side and the materials of each side. Law and
    // friction are the first pair's; bodies of several radii make the rule
    // per_pair_radius (the engine scales each pair to its R*), several
    // materials give it one pairing per material pair (`pairings`).
    const auto in = [](int want, const Body& b) { return want < 0 || want == b.group; };
    int first[2] = {-1, -1};
    std::vector<int> materials[2];
    for (std::size_t i = 0; i < s.bodies.size(); ++i)
        for (int side = 0; side < (wall ? 1 : 2); ++side) {
            const Body& b = s.bodies[i];
            if (!in(side == 0 ? out.group_a : out.group_b, b)) continue;
            const int bi = static_cast<int>(i);
            const int m = needed_material(draft, c, bi, false);
            std::vector<int>& ms = materials[side];
            if (std::find(ms.begin(), ms.end(), m) == ms.end()) ms.push_back(m);
            int& f = first[side];
            if (f < 0) {
                f = bi;
                continue;
            }
            if (b.radius != s.bodies[static_cast<std::size_t>(f)].radius)
                out.per_pair_radius = true;
        }
    const Body& A = s.bodies[static_cast<std::size_t>(first[0])];
    int mb = 0;
    double r_eff = 0;
    if (wall) {
        mb = needed_material(draft, c, out.wall, true);
        r_eff = A.radius;
        materials[1] = {mb};
    } else {
        const Body& B = s.bodies[static_cast<std::size_t>(first[1])];
        mb = B.material;
        r_eff = effective_radius(A.radius, B.radius);
    }
    const HertzMindlin hm = derived(draft, c, A.material, mb, r_eff);
    out.law = hm.normal(c.end);
    out.friction = hm.tangential();
    out.model = hm;
    if (materials[0].size() == 1 && materials[1].size() == 1) return;
    for (const int ma : materials[0])
        for (const int mc : materials[1]) {
            const auto same = [&](const HertzMindlin& p) {
                return std::minmax(p.pairing.material_a, p.pairing.material_b) ==
                       std::minmax(ma, mc);
            };
            if (std::none_of(out.pairings.begin(), out.pairings.end(), same))
                out.pairings.push_back(derived(draft, c, ma, mc, r_eff));
        }
}

} // namespace demlab::scene_detail

namespace demlab {

std::string per_pair_refusal(const Scene& scene, std::string_view what) {
    const ContactRule* r = scene.per_pair_rule();
    if (!r) return {};
    return fmt::format("{}: key 'model': {} cannot run this rule: it covers bodies of several "
                       "{}, so its {} differ per pair, which only the many-body engine's "
                       "splitting schemes compute (demlab run --method verlet or se; "
                       "docs/friction.md, \"Polydisperse materials\"); give the rule one {} per "
                       "side, or 'law' with its parameters",
                       r->where, what, r->per_pair_radius ? "radii" : "materials",
                       r->per_pair_radius ? "stiffnesses 4/3 E* sqrt(R*) and 8 G* sqrt(R*)"
                                          : "parameters (E*, G*, restitution, friction)",
                       r->per_pair_radius ? "radius" : "material");
}

} // namespace demlab
