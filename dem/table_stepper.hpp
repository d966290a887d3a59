// The table method as an engine stepper (the plug-in point of
// dem/stepper.hpp). Per step, Zhang & Whiten (1998) eqs. 15-16:
//   1. every pair's overlap x and rate v at the start of the step; its
//      contact-only change (dv, dx) of the relative normal motion from its
//      lookup (MotionLookup: 2-D table, CurveLookup: normalised curve);
//   2. split between the two bodies by mass along the normal: body a gets
//      -(m/m_a) (dv, dx) n, body b +(m/m_b) (dv, dx) n, m the effective mass
//      (the same split G::apply makes for a force F with F = -m dv);
//      simultaneous contacts of a body are summed;
//   3. free motion with the constant non-contact acceleration g:
//      X += V dt + dX_c + g dt^2/2,  V += dV_c + g dt.
// With Strang = true (the "-strang" methods) gravity is split symmetrically
// instead: V += g dt/2; the contact-only step of every pair from (X, V);
// X += V dt + dX_c; V += dV_c + g dt/2. The positions are those of eq. 16
// but each pair's lookup starts from the rate half a kick later, which makes
// the composition second order in dt (eqs. 15-16 are first order whenever
// gravity acts during a contact: the tables assume the contact acts alone).
// Each pair's increment is computed as if it acted alone from the state at
// the start of the step, as in the paper.
// With Speed = true (a run with a law whose normalised damping depends on
// the impact speed, table_family.hpp) each contact also keeps its impact
// speed, which the lookup's speed_step reads and updates; the runs of the
// other laws instantiate Speed = false and carry none of it.
#pragma once
#include "common/errors.hpp"
#include "dem/system.hpp"
#include "dem/table_motion.hpp"

#include <fmt/core.h>

#include <type_traits>
#include <vector>

namespace demlab::dem {

template <class Sys, class Lookup, bool Strang = false, bool Speed = false>
class TableStepper {
public:
    /// lookups[c]: the lookup of scene contact c.
    TableStepper(const Sys& sys, std::vector<const Lookup*> lookups, double dt)
        : lookups_(std::move(lookups)), dt_(dt), dV_(static_cast<std::size_t>(sys.n), Vec3::Zero()),
          dX_(static_cast<std::size_t>(sys.n), Vec3::Zero()) {
        if constexpr (Speed) impact_.assign(lookups_.size(), 0.0);
    }

    void reset(const Sys&, const State&) {} // no history
    DEMLAB_HOT void step(const Sys& sys, State& s, double dt) {
        // The free bodies' sums are cleared by the update that reads them
        // (below); the fixed bodies' here (they receive increments, never read).
        for (int i = sys.nfree; i < sys.n; ++i)
            dV_[i].setZero(), dX_[i].setZero();
        ++sys.rhs_evals; // one evaluation of every contact per step
        const Vec3 g = sys.gravity;
        if constexpr (Strang)
            for (int i = 0; i < sys.nfree; ++i)
                s.v[i] += (0.5 * dt) * g;
        const double t = static_cast<double>(steps_++) * dt_;
        sys.each_list([&](const auto& list) {
            for (const auto& p : list.items) {
                const PairKin k = p.g.kin(s.x.data(), s.v.data());
                if (!k.in_range) {
                    if constexpr (Speed) impact_[static_cast<std::size_t>(p.slot)] = 0;
                    continue;
                }
                const auto slot = static_cast<std::size_t>(p.slot);
                const TableStep r = [&] {
                    if constexpr (Speed)
                        return lookups_[slot]->speed_step(k.overlap, k.rate, dt, impact_[slot]);
                    else
                        return lookup_step(*lookups_[slot], k.overlap, k.rate, dt);
                }();
                if (r.status == TableStep::ok) {
                    // -m read once: the first store could alias p.m for the
                    // compiler, which then loads and negates it twice
                    const double mn = -p.m;
                    p.g.apply(dV_.data(), mn * r.inc.dv, k.n);
                    p.g.apply(dX_.data(), mn * r.inc.dx, k.n);
                } else if (r.status == TableStep::off_curve) {
                    off_curve(sys, p.g, t, k);
                } else if constexpr (Speed) {
                    if (r.status == TableStep::off_family) off_family(sys, p.g, t, impact_[slot]);
                }
            }
        });
        for (int i = 0; i < sys.nfree; ++i) {
            if constexpr (Strang) {
                s.x[i] += s.v[i] * dt + dX_[i];
                s.v[i] += dV_[i] + (0.5 * dt) * g;
            } else {
                s.x[i] += s.v[i] * dt + dX_[i] + (0.5 * dt * dt) * g;
                s.v[i] += dV_[i] + dt * g;
            }
            dV_[i].setZero(), dX_[i].setZero();
        }
    }

private:
    // A motion lookup knows the run's step (its repeats found once); a curve
    // lookup takes any step.
    static TableStep lookup_step(const Lookup& l, double x, double v, double h) {
        if constexpr (std::is_same_v<Lookup, MotionLookup>)
            return (void)h, l.step(x, v);
        else
            return l.step(x, v, h);
    }
    template <class G>
    static std::string who(const Sys& sys, const G& g) {
        std::string w = sys.ids[g.a];
        if constexpr (std::is_same_v<G, SphereGeometry>)
            w += ", " + sys.ids[g.b];
        else
            w += " (with a wall)";
        return w;
    }
    template <class G>
    [[noreturn]] static void off_family(const Sys& sys, const G& g, double t, double v_imp) {
        throw NumericalError(
            NumericalKind::table_out_of_range,
            fmt::format("table method at t = {} s, bodies {}: impact speed {} m/s is beyond the "
                        "impact speeds the contact's family of normalised curves covers (its "
                        "damping depends on the impact speed; rebuild the tables with a larger "
                        "--vmax)",
                        t, who(sys, g), v_imp));
    }
    template <class G>
    [[noreturn]] static void off_curve(const Sys& sys, const G& g, double t, const PairKin& k) {
        const std::string who = TableStepper::who(sys, g);
        throw NumericalError(
            NumericalKind::table_out_of_range,
            fmt::format(
                "table method at t = {} s, bodies {}: overlap {} m, rate {} m/s lies past the end "
                "of a normalised curve whose contact never ended (no v0 can be found for it)",
                t, who, k.overlap, k.rate));
    }

    std::vector<const Lookup*> lookups_;
    double dt_;
    long steps_ = 0;
    std::vector<Vec3> dV_, dX_;
    std::vector<double> impact_; // Speed: each contact's impact speed (0: apart)
};

} // namespace demlab::dem
