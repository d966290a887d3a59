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

namespace demlab::dem {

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
        lookups.reserve(scene.contacts.size());
        for (std::size_t i = 0; i < scene.contacts.size(); ++i) {
            const Contact& c = scene.contacts[i];
            lookups.emplace_back(ts.curves[i], table::normalise(c.law, c.m_eff).k_over_m);
        }
        std::vector<const CurveLookup*> ptrs;
        for (const auto& l : lookups)
            ptrs.push_back(&l);
        if (m.strang) {
            TableStepper<Sys, CurveLookup, true> stepper(sys, ptrs, rs.dt);
            return drive(sys, stepper, s, rs);
        }
        TableStepper<Sys, CurveLookup> stepper(sys, ptrs, rs.dt);
        return drive(sys, stepper, s, rs);
    }
    // Contacts of one type share a table and its lookup.
    std::map<const table::MotionTable*, std::unique_ptr<MotionLookup>> unique;
    std::vector<const MotionLookup*> ptrs;
    for (const auto& t : ts.motion) {
        auto& l = unique[t.get()];
        if (!l) l = std::make_unique<MotionLookup>(t, rs.dt);
        ptrs.push_back(l.get());
    }
    Result r;
    if (m.strang) {
        TableStepper<Sys, MotionLookup, true> stepper(sys, ptrs, rs.dt);
        r = drive(sys, stepper, s, rs);
    } else {
        TableStepper<Sys, MotionLookup> stepper(sys, ptrs, rs.dt);
        r = drive(sys, stepper, s, rs);
    }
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
