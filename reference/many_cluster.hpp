// One cluster of the many-body reference (many.hpp) over one window: the
// bodies of a component as a sub-scene, integrated by its own CVODE on the
// few-body reference's hybrid model (hybrid.hpp) with its event handling:
// modes from the state at every root, episodes opened and closed, the
// Newton refinement of roots and maxima, restarts of root functions stuck
// at 0, guards at restarts (docs/reference-solver.md). Contacts open at the
// end of the window leave their state (overlap basis, relative position,
// arm, episode) for the next window's cluster.
#pragma once
#include "reference/hybrid.hpp"
#include "reference/many.hpp"

#include <memory>
#include <vector>

namespace demlab::reference::detail {

/// A contact open between windows, in the orientation of its key.
struct OpenContact {
    PairKey key;
    Vec3 D = Vec3::Zero(); // x_a - x_b (body pairs), kept across restarts
    double x0 = 0;         // the overlap, kept as its own number
    Arm arm = Arm::none;
    int episode = -1; // index into Result::episodes
    double overlap_scale = 0;
    // Friction: the spring (in the key's orientation), its mode and slip
    // direction, the switching guards (hybrid.hpp, Pair).
    Vec3 s = Vec3::Zero();
    Slide slide = Slide::stick;
    Vec3 e = Vec3::Zero();
    double guard_force = 0, guard_speed = 0, slip_floor = 0, stop_speed = 0;
    // Rolling resistance: the mode, the rolling's direction, its stop and guard.
    Roll roll = Roll::none;
    Vec3 re = Vec3::Zero();
    double roll_stop = 0, guard_torque = 0, roll_blend = 0;
    bool roll_armed = false;
};

/// What all clusters of a run share.
struct ManyShared {
    const Scene& scene;
    const Options& opt;
    Result& result;
    ManyCounts& counts;
    double speed_scale = 1; // velocity tolerance scale of every cluster (the few-body one's)
    double stick_speed = 0; // m/s: a dashpot's slip ends at |u| = this (Model::stick_speed)
    // Frictional scenes: the work of all normal and all tangential contact
    // forces on the bodies so far (the clusters' W_n, W_t, summed).
    double work_normal = 0, work_tangential = 0;
};

struct ClusterPair {
    int a = 0, b = 0; // local body indices (b: a wall index when wall)
    bool wall = false;
    int rule = 0;                      // Scene::rules index
    const OpenContact* open = nullptr; // its state when it is in contact
    Vec3 D = Vec3::Zero(); // body pairs not in contact: x_a - x_b, b at its nearest image
    bool same(const ClusterPair& o) const {
        return a == o.a && b == o.b && wall == o.wall && rule == o.rule;
    }
};

class Cluster {
public:
    /// bodies: scene indices; x, v, w: their state at t0 (w: frictional
    /// scenes, else empty); pairs in local
    /// indices (a body pair's relative position is its own D, so bodies
    /// meet through periodic faces without one image of the whole cluster).
    Cluster(ManyShared& shared, std::vector<int> bodies, const std::vector<Vec3>& x,
            const std::vector<Vec3>& v, const std::vector<Vec3>& w,
            const std::vector<ClusterPair>& pairs);
    ~Cluster();
    Cluster(const Cluster&) = delete;
    Cluster& operator=(const Cluster&) = delete;

    /// Integrates from t0 (the state given at construction, or where the
    /// last run ended: the same CVODE continues) to t1, events on the way.
    void run(double t0, double t1);
    /// The state at t1 (after run), local body k.
    Vec3 position(int k) const;
    Vec3 velocity(int k) const;
    Vec3 spin(int k) const; // frictional scenes
    /// Contacts open at t1, keyed by scene indices.
    std::vector<OpenContact> open_contacts() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace demlab::reference::detail
