// `demlab run` on a many-body scene (Scene::detected): cli/run_many.cpp.
#pragma once
#include "common/scene.hpp"
#include "dem/engine.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace demlab::cli {

struct ManyArgs {
    std::string method, dir;
    double dt = 0, sample = 0, skin = 0;
    int threads = 1;
    bool vtk = false;
    std::string trajectory = "auto"; // auto (csv up to 64 bodies), none, csv
    std::int64_t max_steps = 0;
    double max_memory = 0;
    dem::Options scheme;         // start-up, Newton and Gear settings of the generic schemes
    double checkpoint_every = 0; // s of simulated time; 0: no checkpoints
    std::string scene_path;      // the scene file (recorded in checkpoints)
    long sort_every = 0;         // steps between memory sorts (ManyOptions::reorder_every)
    std::string reference;       // --reference DIR: scored against it (cli/run_many_score.hpp)
};

/// What checkpoint.bin holds (cli/run_checkpoint.cpp): the command line,
/// the scene file's digest, the outputs so far and the engine's state.
struct RunCheckpoint {
    ManyArgs args;
    std::uint64_t scene_digest = 0;
    std::string energy;            // energy.csv so far
    std::vector<double> vtk_times; // the VTK frames written so far
    std::string engine;            // dem::run_many's state
};

/// Runs a many-body scene; with `resume`, continues the run it was saved
/// from in a.dir.
void run_many_scene(const ManyArgs& a, Scene scene, const RunCheckpoint* resume = nullptr);

std::string encode_checkpoint(const RunCheckpoint& c);
/// The checkpoint in DIR/checkpoint.bin; InputError naming the file.
RunCheckpoint read_run_checkpoint(const std::string& dir);
/// FNV-1a 64 of a file's bytes; InputError naming it when it cannot be read.
std::uint64_t file_digest(const std::string& path, const std::string& what);

} // namespace demlab::cli
