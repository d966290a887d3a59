// demlab's table contacts (Zhang & Whiten 1998, docs/table-method.md) for
// LAMMPS: a motion table read from a file `demlab table build` (or `demlab
// run --method table`'s cache) wrote, checked against the law pair_coeff or
// fix wall/demlab names, and the step of one contact, as the many-body
// table kernel takes it (dem/granular_table_loop.hpp, TableLoop::increment).
//
// The motion table needs no state per contact: its increment over a step is
// a function of the contact's overlap and rate at the step's start alone
// (an approaching state that touches within the step reads the onset grid,
// whose sigma = 1 + x/(v dt) places the onset inside the step). What a
// contact carries from step to step is (x, v) itself, which LAMMPS's atoms
// carry. Laws whose restitution depends on the impact speed (kuwabara-kono,
// general with e != 0) do need one number per contact, the impact speed
// from its onset, for the states their table's grids do not serve (the
// family of curves reads it: increment_speed); fix table/demlab keeps it.
//
// A table built for effective mass m_ref serves pairs of another mass m
// when the law's normal form is free of the mass (tsuji, hertz, power and
// elastic general, alpha != 1): the pair's increment is l times the table's
// at (x/l, v/l), l = (m/m_ref)^(1/(alpha-1)), as in the many-body kernel
// (dem/granular_table.hpp).
#pragma once
#include "common/laws.hpp"
#include "common/table_file.hpp"
#include "dem/table_motion.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace demlab::lammps {

/// A table file as a LAMMPS style reads it.
struct TableContact {
    std::string file;
    std::shared_ptr<const table::MotionTable> table;
    Law law;                                         // the contact's law (given, or the file's)
    std::shared_ptr<const dem::MotionLookup> lookup; // for the run's step (prepare_lookup)
};

/// Reads the motion table in `file` for a contact of law `given` (nullopt:
/// the table's own law is the contact's). `where` prefixes every message
/// ("pair_style demlab: pair_coeff 1 1"). Throws InputError naming the file
/// and what was expected: an unreadable or corrupt file (the reader's
/// message), a curve file, a law, parameter or end rule that differs from
/// the given law's.
TableContact read_table_contact(const std::string& where, const std::string& file,
                                const std::optional<Law>& given);

/// The position of the word "table" in words, or words.size().
std::size_t table_word(std::span<const std::string> words);

/// l = (m/m_ref)^power scales a pair onto a table of another mass; 0 when
/// the law's normal form depends on the mass (no scaling possible).
double mass_power(const Law& law);

/// One contact's table and how its states scale onto it.
struct Served {
    const dem::MotionLookup* lookup = nullptr;
    double inv_m_ref = 1, power = 0; // power 0: the pairs have the table's mass
};

/// How the contacts of effective masses [m_lo, m_hi] are served by `tc`
/// (its lookup prepared). Throws InputError (prefixed by `where`) when the
/// table's mass is not theirs and scaling cannot serve them: a law whose
/// normal form keeps the mass, or a table mass outside [m_lo, m_hi].
Served serve(const std::string& where, const TableContact& tc, double m_lo, double m_hi);

/// Builds tc.lookup for the run's step h; returns the warnings (h below the
/// table step or not a whole multiple of it), as `demlab run` gives them.
std::string prepare_lookup(TableContact& tc, double h);

/// The contact-only change (dv, dx) over the step of a contact of mass m
/// at overlap x and rate v: the many-body kernel's step, operation for
/// operation.
inline dem::TableStep::Status increment(const Served& sv, double m, double x, double v, double& dv,
                                        double& dx) {
    double l = 1;
    if (sv.power != 0) {
        const double q = m * sv.inv_m_ref;
        l = sv.power == 2 ? q * q : std::pow(q, sv.power);
    }
    dem::TableStep r;
    if (l == 1) {
        r = sv.lookup->step(x, v);
    } else {
        const double il = 1 / l;
        r = sv.lookup->step(x * il, v * il);
        r.inc.dv *= l, r.inc.dx *= l;
    }
    dv = r.inc.dv, dx = r.inc.dx;
    return r.status;
}

/// The same for a table whose law's restitution depends on the impact
/// speed: v_imp is the contact's impact speed from its onset (0: none
/// known), updated (dem/table_family.hpp, track_impact). These laws' normal
/// forms keep the mass, so no scaling.
inline dem::TableStep::Status increment_speed(const Served& sv, double x, double v, double h,
                                              double& v_imp, double& dv, double& dx) {
    const dem::TableStep r = sv.lookup->speed_step(x, v, h, v_imp);
    dv = r.inc.dv, dx = r.inc.dx;
    return r.status;
}

} // namespace demlab::lammps
