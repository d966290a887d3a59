// Tables for a run of the table method: read from files the user names, or
// found in (or built into) a cache folder, one per contact type. This is the
// function the command line and the studies call before dem::run; dem/
// itself never builds tables (it cannot link reference/).
#pragma once
#include "common/scene.hpp"
#include "common/table_file.hpp"
#include "reference/table_builder.hpp"

#include <string>
#include <vector>

namespace demlab::reference {

struct TablePlan {
    bool curve = false;     // the curve methods (table-curve[-strang]): normalised curves only
    double dt = 0;          // the run's step, s
    double table_dt = 0;    // the tables' step (0: dt)
    double accuracy = 1e-5; // motion tables: requested accuracy (MotionSpec::accuracy)
    double v_max = 0;       // rate covered (0: speed_bound per contact); the impact speeds of
                            // a speed-dependent law's curve family (motion tables: 2 v_max)
    int lambda_nodes = default_lambda_nodes; // speed-dependent laws: curves of their family
    std::string cache_dir;                   // "" : default_cache_dir()
    bool use_cache = true;                   // false: build in memory, read and write nothing
    /// Table files to use instead of building: one for every contact, or a
    /// single file for all of them. Each is checked against its contact.
    std::vector<std::string> files;
    bool verbose = true; // one line per table built or loaded, on stderr
};

/// "build/tables" (relative to the working folder).
std::string default_cache_dir();

/// A bound on the normal relative speed of a contact: each body's speed
/// from its own energy (kinetic + fall to the lowest wall, or free fall over
/// the run when there is no wall below), summed for the pair, times 1.25.
/// Faster states in a run are stepped by the curve and counted.
double speed_bound(const Scene& scene, const Contact& c);

/// The tables of every contact of the scene for `plan` (see TableSet).
/// Throws InputError for an unsupported law, a file that does not match
/// its contact (the mismatch named) or a bad file; NumericalError when a
/// build fails.
table::TableSet prepare_tables(const Scene& scene, const TablePlan& plan);

/// The cache file a table would have (exposed for tests and `table show`).
std::string cache_file(const TablePlan& plan, const Law& law, double m_eff, double v_max);

} // namespace demlab::reference
