// `demlab demo`: the headline. zhang_whiten_1 and danby_damped through the
// trade-off tool (reference, every classic scheme, the table method when
// the engine lists it), a short table of the cheapest choices per target
// error, and the plots in out/demo/.
#pragma once
#include "studies/tradeoff.hpp"

#include <string>
#include <vector>

namespace demlab::studies {

struct DemoOptions {
    std::string scenes_dir = "data/scenes"; // where the bundled scenes are
    std::string out_dir = "out/demo";
    std::vector<std::string> scenes = {"zhang_whiten_1", "danby_damped"};
    std::vector<double> targets = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    int max_rungs = 11;
    int repeats = 1;
    int rows_per_target = 3; // cheapest methods shown (table methods always)
    /// Methods (empty: every classic scheme, table-curve, table-curve-strang).
    std::vector<std::string> methods;
    bool verbose = true;
};

struct DemoScene {
    std::string scene;
    std::string dir;
    TradeoffResult result;
};

/// Runs every scene (InputError naming --scenes when a file is missing).
std::vector<DemoScene> run_demo(const DemoOptions& opt);

/// The printed table: per scene and target, the cheapest methods meeting
/// it (method, step, error, cost, cost ratio to the cheapest).
std::string demo_table(const std::vector<DemoScene>& scenes, const DemoOptions& opt);

} // namespace demlab::studies
