// The registry of schemes: name -> coefficients and traits. `run`, the
// command line and the tests all go through it.
#include "dem/schemes.hpp"

namespace demlab::dem {
namespace {

// One row per scheme: its traits (SchemeInfo; a field left out after
// `implicit` keeps its default) and its coefficients.
const SchemeEntry entries[] = {
    {.info = {.name = "fe",
              .order = 1,
              .steps = 1,
              .implicit = false,
              .description = "forward Euler",
              .family = "runge-kutta"},
     .coefficients = &forward_euler},
    {.info = {.name = "se",
              .order = 1,
              .steps = 1,
              .implicit = false,
              .description = "symplectic Euler (kick, then drift with the new velocity)",
              .family = "splitting",
              .symplectic = true},
     .coefficients = &symplectic_euler},
    {.info = {.name = "rk2",
              .order = 2,
              .steps = 1,
              .implicit = false,
              .description = "Heun's method (explicit trapezoidal Runge-Kutta)",
              .family = "runge-kutta",
              .evals_per_step = 2},
     .coefficients = &heun},
    {.info = {.name = "rk4",
              .order = 4,
              .steps = 1,
              .implicit = false,
              .description = "classical fourth-order Runge-Kutta",
              .family = "runge-kutta",
              .evals_per_step = 4},
     .coefficients = &classic_rk4},
    {.info = {.name = "ab2",
              .order = 2,
              .steps = 2,
              .implicit = false,
              .description = "second-order Adams-Bashforth",
              .family = "adams",
              .startup_steps = 1},
     .coefficients = Adams{2, false}},
    {.info = {.name = "ab4",
              .order = 4,
              .steps = 4,
              .implicit = false,
              .description = "fourth-order Adams-Bashforth",
              .family = "adams",
              .startup_steps = 3},
     .coefficients = Adams{4, false}},
    {.info = {.name = "abm4",
              .order = 4,
              .steps = 4,
              .implicit = false,
              .description = "fourth-order Adams-Bashforth-Moulton (PECE)",
              .family = "adams",
              .startup_steps = 3,
              .evals_per_step = 2},
     .coefficients = Adams{4, true}},
    {.info = {.name = "bd1",
              .order = 1,
              .steps = 1,
              .implicit = true,
              .description = "first-order backward differences (backward Euler)",
              .family = "bdf"},
     .coefficients = Bdf{1}},
    {.info = {.name = "bd2",
              .order = 2,
              .steps = 2,
              .implicit = true,
              .description = "second-order backward differences (BDF2)",
              .family = "bdf",
              .startup_steps = 1},
     .coefficients = Bdf{2}},
    {.info = {.name = "bd4",
              .order = 4,
              .steps = 4,
              .implicit = true,
              .description = "fourth-order backward differences (BDF4)",
              .family = "bdf",
              .startup_steps = 3},
     .coefficients = Bdf{4}},
    {.info = {.name = "verlet",
              .order = 2,
              .steps = 1,
              .implicit = false,
              .description = "velocity Verlet (kick-drift-kick, predicted velocity in the force)",
              .family = "splitting",
              .symplectic = true},
     .coefficients = &velocity_verlet},
    {.info = {.name = "gear",
              .order = 4,
              .steps = 3,
              .implicit = false,
              .description = "Gear 5-value predictor-corrector for second-order equations",
              .family = "gear",
              .startup_steps = 2,
              .order_position_forces = 5},
     .coefficients = &gear5},
};

// The table methods (Zhang & Whiten 1998; dem/table_*.hpp), kept apart from
// the classic schemes: they need tables (Options::tables) and have no order
// in dt. find_entry and scheme_names know both lists.
const SchemeEntry table_entries[] = {
    {.info = {.name = "table",
              .order = 0,
              .steps = 1,
              .implicit = false,
              .description =
                  "Zhang & Whiten velocity summation: contact increments from a 2-D motion table",
              .family = "table"},
     .coefficients = TableMethod{false}},
    {.info = {.name = "table-curve",
              .order = 0,
              .steps = 1,
              .implicit = false,
              .description = "Zhang & Whiten velocity summation: contact increments from the "
                             "normalised curve (z lookup)",
              .family = "table"},
     .coefficients = TableMethod{true}},
    {.info = {.name = "table-strang",
              .order = 0,
              .steps = 1,
              .implicit = false,
              .description = "The 2-D motion table with gravity split symmetrically (half kick, "
                             "table step, half kick): second order where eqs. 15-16 are first",
              .family = "table"},
     .coefficients = TableMethod{false, true}},
    {.info = {.name = "table-curve-strang",
              .order = 0,
              .steps = 1,
              .implicit = false,
              .description = "The normalised curve (z lookup) with gravity split symmetrically "
                             "(half kick, table step, half kick)",
              .family = "table"},
     .coefficients = TableMethod{true, true}},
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
