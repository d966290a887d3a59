// Method name -> tables (see tables_for.hpp).
#include "studies/tables_for.hpp"

#include "dem/engine.hpp"
#include "dem/schemes.hpp"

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

} // namespace demlab::studies
