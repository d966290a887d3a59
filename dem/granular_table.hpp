// The table methods (Zhang & Whiten 1998) on many-body scenes: which tables
// a detected scene needs, and the kernel that steps it with them.
//
// Tables are shared by law shape, not by pair. A rule whose pairs all have
// one effective mass m (a monodisperse fill, or its wall) reads the table of
// (law, m), as a declared pair would. A rule whose pairs' effective masses
// spread (a polydisperse fill) reads one table built for a reference mass
// m_ref and scales each pair onto it: for a law whose normalised form is
// free of the mass (tsuji, hertz, power and general elastic, alpha != 1),
// the contact equation x'' = -(k/m) x^alpha - a sqrt(k/m) x^((alpha-1)/2) v
// of a pair of mass m is that of mass m_ref for the state scaled by
//     l = (m / m_ref)^(1/(alpha-1))      (x = l x', v = l v', the same dt),
// so the pair's increment is l times the table's at (x/l, v/l). Laws whose
// normal form keeps the mass (linear, general with damping: lambda depends
// on m) or the impact speed (kuwabara-kono) cannot be so shared, and a
// polydisperse rule with them is refused naming it.
#pragma once
#include "common/laws.hpp"
#include "common/scene.hpp"
#include "common/table_file.hpp"
#include "dem/granular_run.hpp"
#include "dem/table_method.hpp"

#include <string>
#include <vector>

namespace demlab::dem {

/// One table of a many-body run: the law, the effective mass it is built
/// for, the rate it must cover (the pairs' bound, scaled), and how a pair
/// scales onto it.
struct ManyTableGroup {
    Law law;
    double m_ref = 0;  // kg: the table's effective mass
    double power = 0;  // l = (m / m_ref)^power; 0: no scaling (every pair has m_ref)
    double v_max = 0;  // m/s: the rate the table should cover (scaled onto m_ref)
    std::string rules; // the rules it serves, for messages
};

/// The tables of a detected scene, with the group of every body rule and
/// wall rule (in RuleTables' order: body_rules, wall_rules).
struct ManyTablePlan {
    std::vector<ManyTableGroup> groups;
    std::vector<int> body_group, wall_group;
};

/// The plan for `scene` (its rules calibrated). Throws InputError naming
/// the rule and law that no table serves: a law without a speed-free normal
/// form, friction, or a polydisperse rule whose law's normal form depends
/// on the effective mass.
ManyTablePlan many_table_plan(const Scene& scene, const std::string& method);

/// Checks `tables` against the plan (one per group, of the method's kind,
/// law, parameters, end rule, effective mass and step): InputError naming
/// the group's rules and every mismatch. Returns the warnings (a run step
/// below or not a multiple of the table step).
std::vector<std::string> check_many_tables(const ManyTablePlan& plan, const table::TableSet& ts,
                                           bool curve, double dt);

/// The table methods' many-body kernel (granular_table_loop.hpp), one per law
/// type, end rule and periodicity; the tables in run.opt.tables.
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_table(ManyRun<W, ForceEnd, Periodic>& run, TableMethod m);

} // namespace demlab::dem
