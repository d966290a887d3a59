// Running a scene with the table method (kernel_table, table_kernel.cpp):
// the tables come ready in Options::tables (dem/ cannot build them: the
// builder is in reference/, which dem/ must not link; the command line and
// the studies build or read them through reference/table_cache.hpp).
#pragma once
#include "common/scene.hpp"
#include "common/table_file.hpp"
#include "dem/engine.hpp"
#include "dem/table_method.hpp"

#include <string>
#include <vector>

namespace demlab::dem {

/// Checks that `tables` serve every contact of the scene with this step:
/// one per contact, of the kind the method needs (curves for table-curve[-strang]);
/// motion tables: same law, parameters, end rule and effective mass, and
/// the table step the run asked for (tables.table_dt); curves: the same
/// normal form. Throws InputError naming the contact and every mismatch.
/// Returns the warnings: a step smaller than the table step (their Fig. 9),
/// a step that is not a whole multiple of it (remainder interpolated).
std::vector<std::string> check_tables(const Scene& scene, double dt, const table::TableSet& tables,
                                      bool curve);

struct RunSetup;
/// The engine's kernel for the table methods (table_kernel.cpp), one per law pack.
template <class... Ls>
Result kernel_table(const RunSetup& rs, TableMethod m);

/// "A-B" for messages.
std::string contact_name(const Scene& scene, const Contact& c);

} // namespace demlab::dem
