// The one step from a method name to the tables its run reads: every
// command, study and benchmark that runs the engine goes through here, so
// the choice of motion tables or curves, and the run's step, are set in one
// place.
#pragma once
#include "common/scene.hpp"
#include "common/table_file.hpp"
#include "reference/table_cache.hpp"

#include <memory>
#include <string>

namespace demlab::studies {

/// Is `method` one of the table methods (family "table")?
bool is_table_method(const std::string& method);

/// The tables a run of `method` at step `dt` reads, prepared by
/// reference::prepare_tables with `plan` (its `curve` and `dt` are set here
/// from the method and the step; everything else is the caller's). nullptr
/// for a classic scheme, which reads none.
std::shared_ptr<const table::TableSet> tables_for(const Scene& scene, const std::string& method,
                                                  double dt, reference::TablePlan plan = {});

/// The tables of a many-body scene (Scene::detected): one per law shape of
/// dem::many_table_plan, in its order, each prepared by
/// reference::prepare_tables for the group's law, reference mass and rate.
std::shared_ptr<const table::TableSet> many_tables_for(const Scene& scene,
                                                       const std::string& method, double dt,
                                                       reference::TablePlan plan = {});

} // namespace demlab::studies
