// A demlab scene as a LAMMPS input (export_lammps.hpp).
#include "cli/export_lammps.hpp"

#include "common/budget.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace demlab::cli {
namespace {

std::string prefix(const Scene& s) {
    return fmt::format("demlab export lammps: {}", s.source);
}

// LAMMPS's mass of a sphere read from a data file (atom_style sphere reads
// diameter and density: AtomVecSphere::data_atom_post), for the density
// search below.
double lammps_mass(double radius, double density) {
    constexpr double MY_PI = 3.14159265358979323846;
    return density * (4.0 * MY_PI / 3.0 * radius * radius * radius);
}

// The density LAMMPS turns back into exactly demlab's mass, when one within
// a few ulps of m / volume does (it nearly always does); else the nearest.
double density_for(double mass, double radius) {
    double d = mass / lammps_mass(radius, 1.0);
    double best = d;
    for (int k = 0; k < 8 && lammps_mass(radius, d) != mass; ++k) {
        d = lammps_mass(radius, d) < mass ? std::nextafter(d, INFINITY) : std::nextafter(d, 0.0);
        if (std::abs(lammps_mass(radius, d) - mass) < std::abs(lammps_mass(radius, best) - mass))
            best = d;
    }
    return lammps_mass(radius, d) == mass ? d : best;
}

// pair_coeff words of a law (lammps/pair_law.hpp reads them): every
// parameter to 17 digits, or with a target restitution the law's other
// parameters and `restitution E speed V` (calibrated by pair_style demlab as
// `demlab run` calibrates a detected rule).
std::string law_words(const Law& law, std::optional<double> target, std::optional<double> speed) {
    std::string s(law_name(law));
    const LawInfo& info = law_info(law);
    for (std::size_t i = 0; i < info.params.size(); ++i) {
        if (target && info.params[i].damping) continue;
        s += fmt::format(" {} {:.17g}", info.params[i].name, info.get(law, i));
    }
    if (end_rule(law) == EndRule::force) s += " end force";
    if (target)
        s += fmt::format(" restitution {:.17g} speed {:.17g}", *target, speed.value_or(1.0));
    return s;
}

std::string wall_fix(const Scene& s, std::size_t w, const std::string& id, const std::string& group,
                     const std::string& words) {
    const Wall& wall = s.walls[w];
    if (std::isfinite(wall.half_width))
        throw InputError(fmt::format("{}: wall '{}' has a finite half_width; fix wall/demlab is "
                                     "an infinite plane",
                                     prefix(s), wall.id));
    return fmt::format("fix {} {} wall/demlab {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {}\n",
                       id, group, wall.point[0], wall.point[1], wall.point[2], wall.normal[0],
                       wall.normal[1], wall.normal[2], words);
}

void check_supported(const Scene& s) {
    if (s.dimension != 3)
        throw InputError(fmt::format("{}: a {}-D scene; the export writes 3-D scenes only",
                                     prefix(s), s.dimension));
    if (const std::string why = per_pair_refusal(s, "export lammps (one pair_coeff per pair of "
                                                    "atom types)");
        !why.empty())
        throw InputError(why);
    if (s.frictional())
        throw InputError(fmt::format("{}: the scene has friction (mu > 0); pair_style demlab is "
                                     "frictionless",
                                     prefix(s)));
    for (const Body& b : s.bodies)
        if (b.fixed())
            throw InputError(fmt::format("{}: body '{}' is fixed (infinite mass); the export "
                                         "writes free bodies only (use a wall)",
                                         prefix(s), b.id));
    if (s.bodies.empty()) throw InputError(fmt::format("{}: the scene has no bodies", prefix(s)));
}

} // namespace

LammpsInput lammps_input(const Scene& s, double dt, double skin, const LammpsTables* tables) {
    check_supported(s);
    // `... table FILE` after a rule's law words (the table's law is checked
    // against them by pair_style demlab and fix wall/demlab)
    const auto table_file = [&](const std::string& f, const std::string& what) {
        if (f.empty())
            throw InputError(fmt::format("{}: --method table: {} covers no moving pair, so it "
                                         "has no table",
                                         prefix(s), what));
        if (f.find_first_of(" \t\"'#$") != std::string::npos)
            throw InputError(fmt::format("{}: --method table: the table file '{}' has a space, "
                                         "quote, '#' or '$' in its path, which a LAMMPS input "
                                         "cannot carry (give --table-cache another folder)",
                                         prefix(s), f));
        return " table " + f;
    };
    const auto table_of = [&](const ContactRule& r) {
        if (!tables) return std::string();
        return table_file(tables->rule_file.at(static_cast<std::size_t>(&r - s.rules.data())),
                          r.where);
    };
    const auto contact_table = [&](const Contact& c) {
        if (!tables) return std::string();
        return table_file(tables->contact_file.at(static_cast<std::size_t>(&c - s.contacts.data())),
                          "a declared contact");
    };
    LammpsInput out;
    out.steps = count_of(s.end_time, dt, "--dt (steps to end_time)");
    const double ratio = s.sample_dt / dt;
    out.dump_every = std::max(1L, std::lround(ratio));
    if (std::abs(static_cast<double>(out.dump_every) - ratio) > 1e-9 * ratio)
        throw InputError(fmt::format("--dt {:g}: the scene's sample interval {:g} s is not a "
                                     "whole number of steps (LAMMPS dumps at steps)",
                                     dt, s.sample_dt));
    double rmax = 0;
    for (const Body& b : s.bodies)
        rmax = std::max(rmax, b.radius);
    if (skin <= 0) skin = 0.1 * rmax;

    // Atom types: one per body (declared pairs) or one per group (rules).
    const std::size_t n = s.bodies.size();
    std::vector<int> type(n);
    int ntypes = 0;
    if (!s.detected) {
        for (std::size_t i = 0; i < n; ++i)
            type[i] = static_cast<int>(i) + 1;
        ntypes = static_cast<int>(n);
    } else {
        const int ungrouped = static_cast<int>(s.groups.size()) + 1;
        for (std::size_t i = 0; i < n; ++i) {
            type[i] = s.bodies[i].group >= 0 ? s.bodies[i].group + 1 : ungrouped;
            ntypes = std::max(ntypes, type[i]);
        }
    }

    std::string coeffs, walls;
    if (!s.detected) {
        std::vector<const Contact*> pair(n * n, nullptr);
        int nwall = 0;
        for (const Contact& c : s.contacts) {
            const auto a = static_cast<std::size_t>(c.a);
            if (c.b_is_wall) {
                const std::string id = fmt::format("w{}", ++nwall);
                walls += fmt::format("group {} id {}\n", id, a + 1);
                walls += wall_fix(s, static_cast<std::size_t>(c.b), id, id,
                                  law_words(c.law, std::nullopt, std::nullopt) + contact_table(c));
                continue;
            }
            const auto b = static_cast<std::size_t>(c.b);
            pair[a * n + b] = pair[b * n + a] = &c;
        }
        for (std::size_t i = 0; i < n; ++i) {
            // A type holds one atom: its own pair never touches; LAMMPS
            // still wants a coefficient for it.
            const Contact* self = nullptr;
            for (std::size_t j = 0; j < n && !self; ++j)
                self = pair[i * n + j];
            // (a table pair: the table of one of its contacts, whose mass
            // pair_style demlab does not check for a type of one atom)
            coeffs += fmt::format("pair_coeff {0} {0} {1}\n", i + 1,
                                  self ? (tables ? contact_table(*self).substr(1)
                                                 : law_words(self->law, std::nullopt, std::nullopt))
                                       : std::string("hertz k 1 # no pair: never touches"));
            for (std::size_t j = i + 1; j < n; ++j) {
                const Contact* c = pair[i * n + j];
                if (!c)
                    throw InputError(fmt::format(
                        "{}: bodies '{}' and '{}' have no [[contact]]; LAMMPS finds every "
                        "touching pair, so every pair of bodies needs one (or use a rule)",
                        prefix(s), s.bodies[i].id, s.bodies[j].id));
                coeffs +=
                    fmt::format("pair_coeff {} {} {}\n", i + 1, j + 1,
                                law_words(c->law, std::nullopt, std::nullopt) + contact_table(*c));
            }
        }
    } else {
        const auto group_of = [&](int t) {
            return t <= static_cast<int>(s.groups.size()) ? t - 1 : -1;
        };
        for (int ti = 1; ti <= ntypes; ++ti)
            for (int tj = ti; tj <= ntypes; ++tj) {
                const ContactRule* rule = nullptr;
                for (const ContactRule& r : s.rules)
                    if (!rule && r.kind == ContactRule::Kind::body_pairs &&
                        r.covers(group_of(ti), group_of(tj)))
                        rule = &r;
                if (!rule)
                    throw InputError(fmt::format(
                        "{}: no body-pair rule covers atom types {} and {} (groups of the "
                        "scene's bodies); LAMMPS needs a law for every pair of types",
                        prefix(s), ti, tj));
                coeffs += fmt::format(
                    "pair_coeff {} {} {}\n", ti, tj,
                    law_words(rule->law, rule->target_restitution, rule->calibration_speed) +
                        table_of(*rule));
            }
        int nwall = 0;
        for (const ContactRule& r : s.rules) {
            if (r.kind != ContactRule::Kind::bodies_with_wall) continue;
            const std::string id = fmt::format("w{}", ++nwall);
            std::string group = "all";
            if (r.group_a >= 0) {
                group = id;
                walls += fmt::format("group {} type {}\n", id, r.group_a + 1);
            }
            walls +=
                wall_fix(s, static_cast<std::size_t>(r.wall), id, group,
                         law_words(r.law, r.target_restitution, r.calibration_speed) + table_of(r));
        }
    }

    // The box: the scene's (periodic or closed faces), or shrink-wrapped.
    Vec3 lo, hi;
    std::string boundary;
    if (s.box) {
        lo = s.box->min, hi = s.box->max;
        for (int k = 0; k < 3; ++k)
            boundary += s.box->periodic[static_cast<std::size_t>(k)] ? " p" : " f";
    } else {
        lo = hi = s.bodies.front().x;
        for (const Body& b : s.bodies)
            for (int k = 0; k < 3; ++k)
                lo[k] = std::min(lo[k], b.x[k] - b.radius),
                hi[k] = std::max(hi[k], b.x[k] + b.radius);
        boundary = " s s s";
    }

    std::string& d = out.data;
    d = fmt::format("LAMMPS data file: {} (scene {}, hash {}), written by demlab export lammps\n\n",
                    s.name, s.source, s.hash);
    d += fmt::format("{} atoms\n{} atom types\n\n", n, ntypes);
    const char* axes[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
        d += fmt::format("{:.17g} {:.17g} {}lo {}hi\n", lo[k], hi[k], axes[k], axes[k]);
    d += "\nAtoms # sphere\n\n";
    for (std::size_t i = 0; i < n; ++i) {
        const Body& b = s.bodies[i];
        d += fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, type[i],
                         2 * b.radius, density_for(b.mass, b.radius), b.x[0], b.x[1], b.x[2]);
    }
    d += "\nVelocities\n\n";
    for (std::size_t i = 0; i < n; ++i) {
        const Body& b = s.bodies[i];
        d += fmt::format("{} {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, b.v[0], b.v[1], b.v[2]);
    }

    std::string& in = out.input;
    in = fmt::format("# {} (scene {}, hash {}) for demlab-lammps, written by demlab export "
                     "lammps:\n# run it in this folder: demlab-lammps -in in.lammps\n"
                     "# atom i is the scene's body i (in scene order): ids in data.lammps\n",
                     s.name, s.source, s.hash);
    in += "units si\natom_style sphere\ndimension 3\nboundary" + boundary + "\n";
    in += "comm_modify vel yes\nread_data data.lammps\n\npair_style demlab\n" + coeffs;
    // Binning needs a box larger than the cutoff, which a shrink-wrapped box
    // of a few bodies may not be: those (declared pairs) take the all-pairs list.
    in += fmt::format("\nneighbor {:.17g} {}\nneigh_modify delay 0 every 1 check yes\n", skin,
                      s.box ? "bin" : "nsq");
    const double g = s.gravity.norm();
    if (g > 0)
        in += fmt::format("fix gravity all gravity {:.17g} vector {:.17g} {:.17g} {:.17g}\n", g,
                          s.gravity[0] / g, s.gravity[1] / g, s.gravity[2] / g);
    in += walls;
    if (tables) {
        in += "# demlab's table method (--method table): the tables' increments, eqs. 15-16\n";
        in += "fix integrate all table/demlab\n";
    } else {
        in += "# demlab's velocity Verlet (--method verlet): the forces see the predicted "
              "velocity\n";
        in += "fix integrate all nve/demlab\n";
    }
    in += fmt::format("timestep {:.17g}\nthermo {}\n", dt, out.dump_every);
    in += fmt::format("dump samples all custom {} dump.lammpstrj id mass radius x y z vx vy vz\n"
                      "dump_modify samples sort id format float %.17g\n",
                      out.dump_every);
    in += fmt::format("run {}\n", out.steps);
    return out;
}

} // namespace demlab::cli
