// The hybrid system the reference solver integrates: bodies moving under
// gravity and the contact forces of the pairs currently in contact.
//
// State: y = [u_0 .. u_{n-1}, v_0 .. v_{n-1}], `dimension` components per
// body, where u_i is body i's displacement since the last restart (not its
// position) and v_i its velocity. At every restart the displacements are
// folded into bases (rebase), kept per body (absolute position, for output)
// and per pair (relative position, or signed distance from the wall, kept
// exactly by adding the small displacement difference, never recomputed
// from large absolute positions), and per pair the overlap itself (x0,
// updated by the change of distance, never recomputed as R - distance).
// CVODE therefore controls the error of the small displacements relative
// to their own size, an overlap of 1e-3 m keeps its digits even far from
// the origin, and an overlap of 1e-7 R keeps them next to the radius.
//
// Each pair has two root functions:
//   g[2i]   = engagement: the overlap x, or min(x, F*scale) for the
//             force end rule, or with min(., half_width - lateral
//             distance) for a finite wall; > 0 exactly when in contact;
//             minus the pair's guard (0 unless it restarted at its boundary);
//   g[2i+1] = the overlap rate v while armed (closest approach of a free
//             pair, maximum or minimum overlap of a contact), else 1;
//             minus the pair's rate_guard (0 unless set: the many-body
//             reference's restarts at a closest approach, many_cluster.cpp).
//
// Frictional clusters of the many-body reference (a Contact with mu > 0)
// extend the state (hybrid_friction.cpp, docs/many-reference.md,
// "Friction"): y = [u, v, w_0 .. w_{n-1} (3 each), s_0 .. s_{p-1} (3 each),
// W_n, W_t], the bodies' angular velocities, each pair's tangential spring
// in the current tangent plane (0 while free), and the work done on the
// bodies by all normal and all tangential forces (energy balance); and
// each pair gets two more root functions, after the 2 p above:
//   g[2p + 2i]     = the mode switch: stick -> slip (mu Fn - |T|) or slip
//                    -> stick (the slip-continuation function), else 1;
//   g[2p + 2i + 1] = the law's force (damped laws with the overlap end
//                    rule: the contact unloads while it pulls), else 1;
// and with rolling resistance (a rule with rolling_mu > 0) one more per
// pair, after the 4 p above (hybrid_rolling.cpp, docs/many-reference.md,
// "Rolling resistance"):
//   g[4p + i]      = rolling -> stuck (w_t . e - roll_stop; before it is
//                    armed, w_t . e leaving [-roll_stop, 2 roll_stop]) or
//                    stuck -> rolling (rolling_mu R* Fn - |M needed| +
//                    guard), else 1.
#pragma once
#include "common/friction.hpp"
#include "common/laws.hpp"
#include "common/scene.hpp"

#include <string>
#include <tuple>
#include <variant>
#include <vector>

namespace demlab::reference::detail {

enum class Mode : unsigned char { free, contact };

/// The tangential mode of a frictional contact (reference/oblique_model's,
/// in 3-D): the spring follows the contact points (stick), sits on the slip
/// limit mu Fn / kt(x) (slip), or is 0 while a damped law pulls (unloaded).
enum class Slide : unsigned char { stick, slip, unloaded };

/// The rolling mode of a contact with rolling resistance (hybrid_rolling.cpp):
/// none (rolling_mu = 0), rolling (the torque rolling_mu R* Fn against the
/// relative rolling velocity w_t) or stuck (w_t held at 0 by the torque needed).
enum class Roll : unsigned char { none, rolling, stuck };

/// What the second root function of a pair watches (the overlap rate v).
enum class Arm : unsigned char {
    none,    // nothing: g = 1
    closest, // free pair: closest approach, v from + to - (two sign changes in one step)
    max,     // contact before its maximum overlap: v from + to -
    min,     // contact after its maximum: v from - to + (a persistent contact)
};

struct Kin {
    double x; // overlap, m
    double v; // overlap rate, m/s (> 0 approaching)
    Vec3 n;   // unit normal from b towards a
};

/// One part of a pair's engagement (overlap, force, lateral extent): its
/// value (a length, > 0 engaged), rate, second derivative (0: unknown) and
/// the rounding level below which the value counts as 0.
struct Part {
    double value, rate, accel, tol;
};

struct Pair {
    int contact = 0; // index into Scene::contacts (its law)
    int a = 0, b = 0;
    bool wall = false;
    PairKey key() const { return {a, b, wall}; } // how results name the pair
    double R = 0;                                // ra + rb, or ra against a wall
    double m = 0;                                // effective mass
    double force_scale = 0; // R / elastic(R): brings F to a length in the engagement
    EndRule end = EndRule::overlap;
    bool finite = false; // a wall with a finite half_width
    double half_width = 0;
    Vec3 wn = Vec3::Zero(); // wall normal
    Vec3 wp = Vec3::Zero(); // wall point
    Vec3 D = Vec3::Zero();  // body pair: x_a - x_b at the last restart
    double Dn = 0;          // body pair: |D|
    // The overlap at the last restart, kept as its own number: the overlap
    // is x0 minus the change of distance since (computed without forming
    // R - distance, which loses digits when the overlap is << R).
    double x0 = 0;
    Mode mode = Mode::free;
    Arm arm = Arm::closest;
    bool persistent = false;
    int episode = -1;         // index into Result::episodes while in contact
    double overlap_scale = 0; // in contact: the episode's estimated maximum overlap, m
    // Offset of the engagement root (g = engagement - guard), fixed from one
    // restart to the next: 0, or +-2 x the rounding band when the pair
    // restarts inside the band on the wrong side of 0 for its mode (a free
    // pair at 0 or just above, a contact at 0 or just below) and its overlap
    // is not already moving to its side (e.g. touching bodies moving in
    // lockstep: rate exactly 0). Without it the root function starts at 0
    // (CVODE deactivates it until it is non-zero at a step end, so the
    // crossing is lost) or on the side it is waiting to reach.
    double guard = 0;
    // Offset of the rate root (g = v - rate_guard): 0, or for a free pair
    // restarted at its closest approach with v at rounding level and
    // falling, 2x that level, so that the rate root starts below 0 and the
    // approach being passed does not fire again (see many_cluster.cpp).
    double rate_guard = 0;
    // Friction (frictional models only): the contact's tangential half, its
    // mode, the spring's direction in slip while the spring is still 0 (a
    // contact that slides from its onset), the spring at the start (a
    // contact handed over from the last window) and the switching roots'
    // guards, 1e-13 of the contact's force and speed scales (oblique_model).
    Friction fr;
    Slide slide = Slide::stick;
    Vec3 e = Vec3::Zero();
    Vec3 s0 = Vec3::Zero();
    double guard_force = 0, guard_speed = 0;
    double slip_floor = 0; // hybrid_friction.cpp: where a slip direction's rate is bounded
    double stop_speed = 0; // with a dashpot: the slip root's |u| (Model::stick_speed, or below)
    // Rolling resistance (hybrid_rolling.cpp): the mode, the direction the
    // rolling began along (its stop root's), R*, the summed 1/I of the two
    // bodies (q), the stop's angular speed, the stuck root's guard and the
    // rolling direction's blend (the torque is along w_t + roll_blend re).
    Roll roll = Roll::none;
    Vec3 re = Vec3::Zero();
    double r_eff = 0, q = 0, roll_stop = 0, guard_torque = 0, roll_blend = 0;
    bool roll_armed = false; // rolling: its stop root armed (w_t . re has left 0)
};

/// A frictional contact's kinematics and forces at a state.
struct Tangent {
    Kin k;
    Vec3 ndot = Vec3::Zero(); // rate of the normal (0 against a wall)
    Vec3 u = Vec3::Zero();    // tangential slip velocity of the contact points (a's minus b's)
    Vec3 s = Vec3::Zero();    // the spring, projected onto the tangent plane
    double F = 0, Fn = 0, kt = 0;
    double gamma = 0;        // the tangential dashpot, damping sqrt(m kt(x)) (0 without)
    Vec3 T = Vec3::Zero();   // the stick (trial) force -(kt s + gamma u) (on a)
    Vec3 Ft = Vec3::Zero();  // the force of the current mode (on a)
    Vec3 dir = Vec3::Zero(); // slip: the spring's direction, u's with a dashpot (Ft = -mu Fn dir)
};

template <class L>
struct Bucket {
    std::vector<int> pairs;
    std::vector<L> laws;
};
template <class V>
struct BucketsOf;
template <class... L>
struct BucketsOf<std::variant<L...>> {
    using type = std::tuple<Bucket<L>...>;
};

class Model {
public:
    explicit Model(const Scene& scene);

    int dimension() const { return dim_; }
    int bodies() const { return nb_; }
    long size() const {
        return 2L * nb_ * dim_ +
               (frictional_ ? 3L * (nb_ + static_cast<long>(pairs.size())) + 2 : 0);
    }
    /// Root functions: 2 per pair, 4 with friction, 5 with rolling resistance.
    int root_count() const {
        return static_cast<int>(pairs.size()) * (frictional_ ? (rolling_ ? 5 : 4) : 2);
    }
    bool frictional() const { return frictional_; }
    bool rolling() const { return rolling_; }

    void initial_state(double* y) const;
    /// 0 on success; -1 (unrecoverable) with `failure` set on a non-finite force.
    int rhs(const double* y, double* ydot);
    void roots(const double* y, double* g);
    /// Root directions for the current modes and arms (CVodeSetRootDirection).
    void directions(int* dir) const;

    Kin kinematics(int pair, const double* y) const;
    /// The mode the state asks for: from the sign of the engagement, and at
    /// a boundary (|value| at rounding level) from its first (then second)
    /// time derivative. `boundary` tells whether derivatives decided.
    Mode decide(int pair, const double* y, const double* ydot, bool* boundary) const;
    /// Time since the engagement crossed 0, from its value and rate (a
    /// Newton step: refines CVODE's root, located only to ~100 eps times
    /// the local time). NaN when the rate is 0.
    double since_crossing(int pair, const double* y, const double* ydot) const;
    /// Second time derivative of the overlap.
    double overlap_accel(int pair, const double* y, const double* ydot) const;
    /// Folds displacements into the bases; u = 0 afterwards.
    void rebase(double* y);
    /// Sets every pair's Pair::guard for a restart from y; the number set.
    int guard_boundaries(const double* y);
    /// Sets every pair's Pair::rate_guard for a restart from y (ydot its
    /// rhs): free pairs at their closest approach (rate within 8 eps of the
    /// bodies' speeds, second derivative < 0); the number set.
    int guard_passed_approaches(const double* y, const double* ydot);

    Vec3 position(const double* y, int body) const;
    Vec3 velocity(const double* y, int body) const;
    /// Per-component absolute tolerance scales (length for u, speed for v).
    /// A body in contact scales its displacements by the smallest
    /// Pair::overlap_scale of its contacts (not its radius).
    void tolerance_scales(double* s) const;
    /// 10 x the overlap at which the elastic energy equals the kinetic
    /// energy of an impact at `speed` (the elastic maximum overlap), or the
    /// static overlap under the pair's weight if larger; at most R.
    double overlap_estimate(int pair, double speed) const;

    const Law& law(int pair) const { return laws_[pair]; }
    void set_law(int pair, const Law& law);
    /// "A-B, A-floor" for the pairs in contact.
    std::string in_contact() const;

    // Friction (hybrid_friction.cpp; frictional models only).
    Vec3 spin(const double* y, int body) const { return load3(y + ow() + 3 * body); }
    Vec3 spring(const double* y, int pair) const { return load3(y + os() + 3 * pair); }
    /// W_n, W_t: the work of the normal and the tangential forces on the bodies.
    double work_normal(const double* y) const { return y[oe()]; }
    double work_tangential(const double* y) const { return y[oe() + 1]; }
    Tangent tangent(int pair, const double* y) const;
    /// The slip-continuation function (> 0: slip goes on), ydot the rhs at y;
    /// with a tangential dashpot |u| - stick_speed (ydot unused).
    double slip_rate(int pair, const double* y, const double* ydot) const;
    /// The spring the contact holds: the state's, or in slip with a dashpot
    /// (where the state's is not integrated) the slip limit along u.
    Vec3 spring_now(int pair, const double* y) const;
    /// At onset: the spring born (0), the mode from the leading terms a
    /// moment delta after onset; the guards from the pair's overlap scale.
    void spring_onset(int pair, double* y, double delta);
    /// At separation: the spring dropped.
    void spring_drop(int pair, double* y);
    /// The stick limit reached: the spring truncated to the slip limit,
    /// slip when the slip-continuation function is positive (true).
    bool stick_limit(int pair, double* y);
    /// Slip ends: stick with the spring at the slip limit (false: with a
    /// dashpot, the slip's direction renewed instead, slip goes on).
    bool slip_end(int pair, double* y);
    /// With a dashpot: the direction the slip stops along (slip_end).
    Vec3 stop_direction(int pair, const Tangent& t) const;
    /// The law's force fell to 0 (unloaded) or rose from it (stick, s = 0).
    void force_zero(int pair, double* y);
    /// The friction roots' directions (dir + 2 p).
    void friction_directions(int* dir) const;
    // Rolling resistance (hybrid_rolling.cpp; models with rolling only).
    /// The contact's relative rolling velocity w_t (w_a - w_b, its part
    /// along n removed), its twist rate wn and its torque limit rolling_mu R* Fn.
    struct Rolling {
        Vec3 wt = Vec3::Zero();
        double wn = 0, limit = 0;
    };
    Rolling rolling_state(int pair, const Tangent& t, const double* y) const;
    /// At onset: rolling when |w_t| > roll_stop, else stuck; the guard and
    /// the blend from the contact's torque and time scales.
    void roll_onset(int pair, const double* y);
    /// At separation: no rolling mode.
    void roll_drop(int pair);
    /// The rolling root of the pair fired: stuck -> rolling, rolling ->
    /// stuck, or (w_t turned away from re) re renewed. True for a switch.
    bool roll_switch(int pair, double* y);
    /// Every restart: stuck contacts whose needed torque is at the limit
    /// roll, the others' w_t is projected to 0 (the constraint's drift);
    /// the rotational energy this changes goes into W_t. The number released.
    int roll_restart(double* y);
    /// The velocity tolerance scale (the guards' speed scale).
    double speed_scale = 1;
    /// Contacts with a tangential dashpot: the slip speed |u| at which slip
    /// ends (m/s; hybrid_friction.cpp: slip -> stick is |u| reaching 0, a
    /// root without a sign change, so the root is |u| - stick_speed).
    double stick_speed = 0;

    std::vector<Pair> pairs;
    long rhs_evals = 0;
    long force_evals = 0;
    long past_root = 0; // contact forces evaluated at negative overlap
    std::string failure;

private:
    static Vec3 load3(const double* p) { return {p[0], p[1], p[2]}; }
    long ow() const { return 2L * nb_ * dim_; }
    long os() const { return ow() + 3L * nb_; }
    long oe() const { return os() + 3L * static_cast<long>(pairs.size()); }
    void friction_rhs(const double* y, double* yd) const;
    void friction_roots(const double* y, double* g);
    void rolling_rhs(const double* y, double* yd);
    void rolling_roots(const double* y, double* g);
    /// One group of stuck contacts (coupled through shared bodies): the
    /// torques mu (2 per contact, in each contact's tangent basis) of least
    /// sum q |M|^2 with P_k (delta_a - delta_b) = b_k, delta_c = 1/I_c sum
    /// of the torques on c (hybrid_rolling.cpp).
    void stuck_solve(const std::vector<int>& group, const std::vector<Vec3>& n,
                     const std::vector<Vec3>& b, std::vector<Vec3>& M) const;
    void stuck_groups();
    void start_rolling(int pair, const Vec3& dir);
    Vec3 load(const double* p) const {
        return dim_ == 3 ? Vec3(p[0], p[1], p[2]) : Vec3(p[0], p[1], 0.0);
    }
    const double* u(const double* y, int i) const { return y + i * dim_; }
    const double* v(const double* y, int i) const { return y + (nb_ + i) * dim_; }
    Kin kin(const Pair& p, const double* y) const;
    int parts(int pair, const double* y, const double* ydot, Part* out) const;
    double lateral(const Pair& p, const double* y, double* rate) const;
    template <class L>
    double engagement(const Pair& p, const L& law, const double* y) const;
    /// Calls f(index, pair, law) with the law's concrete type, bucket by bucket.
    template <class F>
    void each(F&& f) const;

    const Scene& scene_;
    int dim_ = 3;
    int nb_ = 0;
    Vec3 gravity_ = Vec3::Zero();
    std::vector<double> inv_m_;
    std::vector<double> inv_i_; // 1 / (2/5 m r^2), 0 for a fixed body
    bool frictional_ = false;
    std::vector<double> scratch_; // a right-hand side for the slip roots
    bool rolling_ = false;
    std::vector<int> rolling_pairs_;      // pairs with rolling_mu > 0
    std::vector<Vec3> roll_m_;            // their torque on a at the last rhs
    std::vector<std::vector<int>> stuck_; // the stuck contacts, by group
    bool stuck_dirty_ = true;             // stuck_ to be rebuilt
    std::vector<char> moves_;
    std::vector<Vec3> X_; // absolute positions at the last restart
    std::vector<Law> laws_;
    std::vector<int> slot_; // position of each pair in its bucket
    BucketsOf<Law>::type buckets_;
};

} // namespace demlab::reference::detail
