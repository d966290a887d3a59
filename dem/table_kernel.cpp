// Kernel of the table methods (family "table"): the scene's system,
// one lookup per contact from Options::tables, TableStepper, the engine's
// driver (episodes, samples, blow-up checks and the observer unchanged).
#include "common/errors.hpp"
#include "dem/kernels.hpp"
#include "dem/system_build.hpp"
#include "dem/table_run.hpp"
#include "dem/table_stepper.hpp"

#include <fmt/core.h>

#include <cstdio>
#include <map>
#include <type_traits>

namespace demlab::dem {

namespace {

template <class Sys, class Lookup, bool Strang, bool Speed = false>
Result drive_table(const Sys& sys, std::vector<const Lookup*> ptrs, State& s, const RunSetup& rs) {
    TableStepper<Sys, Lookup, Strang, Speed> stepper(sys, std::move(ptrs), rs.dt);
    return drive(sys, stepper, s, rs);
}

/// Whether the pack holds a law whose normal form can depend on the impact
/// speed: only those packs instantiate the Speed steppers.
template <class... Ls>
constexpr bool may_depend_on_speed = (std::is_same_v<Ls, KuwabaraKono> || ...) ||
                                     (std::is_same_v<Ls, General> || ...);

} // namespace

template <class... Ls>
Result kernel_table(const RunSetup& rs, TableMethod m) {
    const Scene& scene = *rs.scene;
    const Options& opt = *rs.opt;
    if (!opt.tables)
        throw InputError(fmt::format(
            "--method {}: no tables were given to the engine (the command line builds or "
            "reads them: `demlab run` does, or `demlab table build` writes one)",
            m.curve ? "table-curve" : "table"));
    const table::TableSet& ts = *opt.tables;
    if (opt.table_warnings)
        for (const std::string& w : check_tables(scene, rs.dt, ts, m.curve))
            fmt::print(stderr, "demlab: warning: {}\n", w);
    else
        check_tables(scene, rs.dt, ts, m.curve);
    State s;
    const auto sys = build_system<Ls...>(scene, s);
    using Sys = System<Ls...>;
    if (m.curve) {
        std::vector<CurveLookup> lookups;
        std::vector<std::unique_ptr<FamilyLookup>> families(scene.contacts.size());
        lookups.reserve(scene.contacts.size());
        bool speed = false;
        for (std::size_t i = 0; i < scene.contacts.size(); ++i) {
            const Contact& c = scene.contacts[i];
            const double km = table::normalise_family(c.law, c.m_eff).k_over_m;
            lookups.emplace_back(ts.curves[i], km);
            if (i < ts.families.size() && ts.families[i]) {
                families[i] = std::make_unique<FamilyLookup>(ts.families[i], km);
                speed = true;
            }
        }
        if constexpr (may_depend_on_speed<Ls...>) {
            if (speed) {
                std::vector<SpeedCurveLookup> both(lookups.size());
                std::vector<const SpeedCurveLookup*> ptrs;
                for (std::size_t i = 0; i < lookups.size(); ++i) {
                    both[i] = {&lookups[i], families[i].get()};
                    ptrs.push_back(&both[i]);
                }
                return m.strang ? drive_table<Sys, SpeedCurveLookup, true, true>(sys, ptrs, s, rs)
                                : drive_table<Sys, SpeedCurveLookup, false, true>(sys, ptrs, s, rs);
            }
        }
        std::vector<const CurveLookup*> ptrs;
        for (const auto& l : lookups)
            ptrs.push_back(&l);
        return m.strang ? drive_table<Sys, CurveLookup, true>(sys, ptrs, s, rs)
                        : drive_table<Sys, CurveLookup, false>(sys, ptrs, s, rs);
    }
    // Contacts of one type share a table and its lookup.
    std::map<const table::MotionTable*, std::unique_ptr<MotionLookup>> unique;
    std::vector<const MotionLookup*> ptrs;
    bool speed = false;
    for (const auto& t : ts.motion) {
        auto& l = unique[t.get()];
        if (!l) l = std::make_unique<MotionLookup>(t, rs.dt);
        ptrs.push_back(l.get());
        speed = speed || !t->family.empty();
    }
    Result r;
    if constexpr (may_depend_on_speed<Ls...>)
        if (speed)
            r = m.strang ? drive_table<Sys, MotionLookup, true, true>(sys, ptrs, s, rs)
                         : drive_table<Sys, MotionLookup, false, true>(sys, ptrs, s, rs);
    if (!speed || !may_depend_on_speed<Ls...>)
        r = m.strang ? drive_table<Sys, MotionLookup, true>(sys, ptrs, s, rs)
                     : drive_table<Sys, MotionLookup, false>(sys, ptrs, s, rs);
    for (const auto& [t, l] : unique)
        if (l->outside() > 0)
            fmt::print(stderr,
                       "demlab: note: {} contact-steps left the table's grid (|v| > {} m/s or "
                       "x > {} m) and were stepped by the normalised curve instead\n",
                       l->outside(), t->v_max, t->x_max);
    return r;
}

#define DEMLAB_INSTANTIATE(...)                                                                    \
    template Result kernel_table<__VA_ARGS__>(const RunSetup&, TableMethod);
DEMLAB_FOR_EACH_LAW_PACK(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
