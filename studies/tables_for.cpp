// Method name -> tables (see tables_for.hpp).
#include "studies/tables_for.hpp"

#include "dem/engine.hpp"
#include "dem/granular_table.hpp"
#include "dem/schemes.hpp"

#include <fmt/core.h>

namespace demlab::studies {

bool is_table_method(const std::string& method) {
    const dem::SchemeInfo* info = dem::find_scheme(method);
    return info && info->family == "table";
}

std::shared_ptr<const table::TableSet> tables_for(const Scene& scene, const std::string& method,
                                                  double dt, reference::TablePlan plan) {
    if (!is_table_method(method)) return nullptr;
    plan.curve = dem::table_uses_curves(method);
    plan.dt = dt;
    return std::make_shared<const table::TableSet>(reference::prepare_tables(scene, plan));
}

std::shared_ptr<const table::TableSet> many_tables_for(const Scene& scene,
                                                       const std::string& method, double dt,
                                                       reference::TablePlan plan) {
    if (!is_table_method(method)) return nullptr;
    const dem::ManyTablePlan groups = dem::many_table_plan(scene, method);
    plan.curve = dem::table_uses_curves(method);
    plan.dt = dt;
    auto out = std::make_shared<table::TableSet>();
    out->kind = plan.curve ? table::TableSet::Kind::curve : table::TableSet::Kind::motion;
    for (std::size_t k = 0; k < groups.groups.size(); ++k) {
        const dem::ManyTableGroup& g = groups.groups[k];
        // one body of the reference mass against a wall: a contact whose
        // effective mass is exactly m_ref
        Scene one;
        one.name = scene.name;
        one.source = scene.source;
        Body b;
        b.id = fmt::format("law shape {} ({})", k + 1, g.rules);
        b.mass = g.m_ref;
        one.bodies.push_back(b);
        Wall w;
        w.id = fmt::format("m_eff {:.6g} kg", g.m_ref);
        one.walls.push_back(w);
        Contact c;
        c.b_is_wall = true;
        c.law = g.law;
        c.m_eff = g.m_ref;
        one.contacts.push_back(c);
        plan.v_max = g.v_max;
        const table::TableSet ts = reference::prepare_tables(one, plan);
        out->table_dt = ts.table_dt;
        out->motion.push_back(ts.motion.at(0));
        out->curves.push_back(ts.curves.at(0));
        out->families.push_back(ts.families.empty() ? nullptr : ts.families.at(0));
        out->sources.push_back(ts.sources.at(0));
        out->build_seconds += ts.build_seconds, out->load_seconds += ts.load_seconds;
        out->built += ts.built, out->loaded += ts.loaded;
    }
    return out;
}

} // namespace demlab::studies
