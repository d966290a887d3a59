// The registry of schemes: name -> coefficients and traits. `run`, the
// command line and the tests all go through it.
#include "dem/schemes.hpp"

namespace demlab::dem {
namespace {

// {name, order, steps, implicit, description, family, startup_steps,
//  symplectic, evals_per_step[, order_position_forces]}, coefficients
const SchemeEntry entries[] = {
    {{"fe", 1, 1, false, "forward Euler", "runge-kutta", 0, false, 1}, &forward_euler},
    {{"se", 1, 1, false, "symplectic Euler (kick, then drift with the new velocity)", "splitting",
      0, true, 1},
     &symplectic_euler},
    {{"rk2", 2, 1, false, "Heun's method (explicit trapezoidal Runge-Kutta)", "runge-kutta", 0,
      false, 2},
     &heun},
    {{"rk4", 4, 1, false, "classical fourth-order Runge-Kutta", "runge-kutta", 0, false, 4},
     &classic_rk4},
    {{"ab2", 2, 2, false, "second-order Adams-Bashforth", "adams", 1, false, 1}, Adams{2, false}},
    {{"ab4", 4, 4, false, "fourth-order Adams-Bashforth", "adams", 3, false, 1}, Adams{4, false}},
    {{"abm4", 4, 4, false, "fourth-order Adams-Bashforth-Moulton (PECE)", "adams", 3, false, 2},
     Adams{4, true}},
    {{"bd1", 1, 1, true, "first-order backward differences (backward Euler)", "bdf", 0, false, 1},
     Bdf{1}},
    {{"bd2", 2, 2, true, "second-order backward differences (BDF2)", "bdf", 1, false, 1}, Bdf{2}},
    {{"bd4", 4, 4, true, "fourth-order backward differences (BDF4)", "bdf", 3, false, 1}, Bdf{4}},
    {{"verlet", 2, 1, false, "velocity Verlet (kick-drift-kick, predicted velocity in the force)",
      "splitting", 0, true, 1},
     &velocity_verlet},
    {{"gear", 4, 3, false, "Gear 5-value predictor-corrector for second-order equations", "gear", 2,
      false, 1, 5},
     &gear5},
};

// The table methods (Zhang & Whiten 1998; dem/table_*.hpp), kept apart from
// the classic schemes: they need tables (Options::tables) and have no order
// in dt. find_entry and scheme_names know both lists.
const SchemeEntry table_entries[] = {
    {{"table", 0, 1, false,
      "Zhang & Whiten velocity summation: contact increments from a 2-D motion table", "table", 0,
      false, 1},
     TableMethod{false}},
    {{"table-curve", 0, 1, false,
      "Zhang & Whiten velocity summation: contact increments from the normalised curve (z "
      "lookup)",
      "table", 0, false, 1},
     TableMethod{true}},
    {{"table-strang", 0, 1, false,
      "The 2-D motion table with gravity split symmetrically (half kick, table step, half "
      "kick): second order where eqs. 15-16 are first",
      "table", 0, false, 1},
     TableMethod{false, true}},
    {{"table-curve-strang", 0, 1, false,
      "The normalised curve (z lookup) with gravity split symmetrically (half kick, table step, "
      "half kick)",
      "table", 0, false, 1},
     TableMethod{true, true}},
};

const auto table_infos = [] {
    std::array<SchemeInfo, std::size(table_entries)> a{};
    for (std::size_t i = 0; i < std::size(table_entries); ++i)
        a[i] = table_entries[i].info;
    return a;
}();

const auto infos = [] {
    std::array<SchemeInfo, std::size(entries)> a{};
    for (std::size_t i = 0; i < std::size(entries); ++i)
        a[i] = entries[i].info;
    return a;
}();

} // namespace

std::span<const SchemeInfo> schemes() {
    return infos;
}

std::span<const SchemeInfo> table_schemes() {
    return table_infos;
}

const SchemeInfo* find_scheme(std::string_view name) {
    const SchemeEntry* e = find_entry(name);
    return e ? &e->info : nullptr;
}

const SchemeEntry* find_entry(std::string_view name) {
    for (const auto& e : entries)
        if (e.info.name == name) return &e;
    for (const auto& e : table_entries)
        if (e.info.name == name) return &e;
    return nullptr;
}

bool table_uses_curves(std::string_view method) {
    const SchemeEntry* e = find_entry(method);
    const TableMethod* m = e ? std::get_if<TableMethod>(&e->coefficients) : nullptr;
    return m && m->curve;
}

std::string scheme_names() {
    std::string s;
    for (const auto& e : entries) {
        if (!s.empty()) s += ", ";
        s += e.info.name;
    }
    for (const auto& e : table_entries)
        s += ", " + std::string(e.info.name);
    return s;
}

} // namespace demlab::dem
