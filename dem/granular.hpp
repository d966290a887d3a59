// The many-body engine: scenes whose contacts are found by detection
// (Scene::detected, `[[fill]]` blocks). Bodies are structure of arrays, the
// pairs come from the Verlet list of dem/neighbour.hpp (rebuilt when some
// body has moved half the skin), and the per-pair state lives in one
// contact-set layer aligned with the list (granular_pairs.hpp), carried
// across rebuilds by key. The force loop is written once per law type and
// end rule (granular_forces.hpp). The splitting schemes (`verlet`, `se`)
// have a loop of their own that tracks the pairs in its one force
// evaluation per step; the other explicit, multistep and implicit schemes
// run the few-body engine's generic steppers through an adapter
// (granular_generic.hpp), the implicit ones with a sparse Newton solve.
// The table methods have a kernel of their own (granular_table.hpp).
//
// Threads: the result is the same bit for bit whatever the thread count.
// Each body sums its contact forces in one fixed order (the pairs in which
// it is the second body, by first body; then those in which it is the
// first, by second body; then its walls, by wall), whether the forces are
// scattered by one thread or computed per pair and gathered per body by many.
#pragma once
#include "common/budget.hpp"
#include "common/scene.hpp"
#include "common/trajectory.hpp"
#include "dem/engine.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace demlab::table {
struct TableSet;
}

namespace demlab::dem {

struct ManyOptions {
    std::string method = "verlet"; // any scheme of the registry
    double dt = 0;                 // s
    double sample_dt = 0;          // 0: the scene's sample interval
    int threads = 1;
    double skin = 0; // m; 0: 0.2 x the smallest radius
    std::int64_t max_steps = default_max_steps;
    double max_memory = 0;        // bytes; 0: half the machine's
    bool keep_trajectory = false; // samples into ManyResult::result (checked against memory)
    bool keep_episodes = false;   // every episode into ManyResult::result
    bool progress = false;        // a progress line on stderr when it is a terminal
    // the generic schemes' settings, as dem::Options
    Startup startup = Startup::rk4;
    double newton_tol = Options{}.newton_tol;
    int newton_max_iter = Options{}.newton_max_iter;
    GearVariant gear_variant = GearVariant::automatic;
    // Checkpoints: at every checkpoint_steps-th step (0: none; never the
    // last) the engine's state goes to `checkpoint`, with the step. With
    // `resume` (a state so written; resume_source names it in errors) the
    // run continues from it instead of starting.
    // The free bodies are sorted in memory again at the first list rebuild
    // at least this many steps after the last sort (0: never).
    long reorder_every = 0;
    long checkpoint_steps = 0;
    std::function<void(long step, const std::string& state)> checkpoint;
    const std::string* resume = nullptr;
    std::string resume_source;
    // Set by run_many(Scene&&), not by callers: the scene's body list, freed
    // once the engine has the bodies in its own arrays.
    std::vector<Body>* release_bodies = nullptr;
    // The table methods: one table (or curve) per law shape of the scene,
    // in the order of many_table_plan (granular_table.hpp).
    std::shared_ptr<const table::TableSet> tables;
};

/// Energies at a sample (J). dissipated = E(0) - E(t): the work of the
/// dashpots plus whatever energy the scheme gains or loses.
struct Energies {
    double kinetic = 0, gravity = 0, elastic = 0, dissipated = 0;
    double rotational = 0; // bodies that rotate (frictional scenes)
    long contacts = 0;     // pairs (and body-wall pairs) in contact
};

/// One sample's state, bodies in the engine's order: id[k] is the scene
/// index of the body stored at k. Positions are wrapped into the box on
/// periodic axes.
struct ManySample {
    long step = 0;
    double t = 0;
    std::span<const double> x, y, z, vx, vy, vz, radius;
    std::span<const std::int32_t> id;
    Energies energy;
    std::span<const double> wx{}, wy{}, wz{}; // angular velocities (empty: no rotation)
};
using SampleSink = std::function<void(const ManySample&)>;

/// Min, median and max of one episode quantity.
struct Spread {
    double min = nan, median = nan, max = nan;
};
struct ContactStatistics {
    long episodes = 0; // completed (separated) episodes
    long open = 0;     // still in contact at the end
    Spread impact_speed, restitution, max_overlap;
};

struct ManyResult {
    Result result; // cost; episodes and trajectory when asked for
    ContactStatistics statistics;
    long rebuilds = 0;
    long sorts = 0;         // memory sorts of the bodies (ManyOptions::reorder_every)
    double neighbour_s = 0; // wall time in list builds
    int threads = 1;
    std::size_t bytes = 0; // heap bytes of the engine's state at the end
    double particle_steps_per_s = 0;
    long table_outside = 0; // table methods: contact-steps off the grid
    long table_curve = 0;   // table methods: contact-steps the curve served (off the grid or
                            // near the separation strip, docs/table-method.md section 3)
    std::vector<std::string> table_warnings; // table methods: step against table step
    // frictional runs: touching body-pair evaluations the vector kernel made
    // in this process (dem/granular_friction_simd.hpp; 0 on the scalar loop)
    long friction_lane_pairs = 0;
};

/// Why the scheme cannot serve a many-body scene, or empty.
std::string many_body_refusal(const std::string& method);
/// Why a frictional scene cannot run with the scheme here, or empty.
std::string friction_refusal(const Scene& scene, const std::string& method);

/// Runs a detected scene. Throws InputError before starting for a bad
/// option or a scheme it cannot serve; NumericalError (the time and bodies
/// named) when a body leaves a closed box, a state turns non-finite or the
/// energy grows past what the scene can supply.
ManyResult run_many(const Scene& scene, const ManyOptions& opt, const SampleSink& sink = {});
/// As run_many, for a scene the caller gives up: its body list is freed as
/// soon as the engine holds the bodies (at 10^5 bodies about 13 MB, an
/// eighth of the run's peak), and `scene.bodies` is empty afterwards; the
/// rest of the scene stays.
ManyResult run_many(Scene&& scene, const ManyOptions& opt, const SampleSink& sink = {});

} // namespace demlab::dem
