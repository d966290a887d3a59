// How the engine is put together, and how a contact integrator plugs in.
//
//   Scene ──build_system<Ls...>──▶ System   (bodies, gravity, pair lists per
//                                             law type x end rule x geometry)
//   SchemeEntry (schemes.hpp: coefficients) ──▶ Stepper of its family
//   drive(system, stepper, ...)  (driver.hpp): the time loop: step, blow-up
//        check, episode tracking (episodes.hpp), restart, samples, observer
//
// engine.cpp resolves both choices once per run: std::visit over the laws of
// the scene picks the System's law types (one type, or all of them for a
// mixed scene), std::visit over the scheme's Coefficients picks the family.
// Each family's drive<> is compiled in its own kernel_<family>.cpp.
//
// A stepper is any type with
//     void reset(const Sys&, const State&);     // forget history (start-up next)
//     void step(const Sys&, State&, double dt); // advance the free bodies by dt
// It reads the system only through Sys::accel (accelerations of the free
// bodies at given positions and velocities), Sys::jacobian (their
// derivatives, for implicit schemes) and Sys::each_list (the pair lists, for
// integrators that treat contacts themselves). Steppers throw
// NewtonFailure; the driver turns it into a NumericalError naming the step,
// the time and the bodies.
//
// The table methods (Zhang & Whiten 1998, eqs. 15-16) plug in as such a
// stepper, `TableStepper<Sys>` (dem/table_stepper.hpp), which per step
//   1. for every pair list (Sys::each_list; each Item has law, m, contact and
//      its geometry G with kin(x, v) and the bodies' inverse masses) reads
//      the pair's overlap x and rate v, looks up (dv, dx) of the relative
//      normal motion for one step in the pair's table, and splits it between
//      the two bodies by mass along the normal (G::apply does that split for
//      a force; the table needs the same with dv and dx);
//   2. adds the free motion with the constant non-contact acceleration
//      (gravity): X += V dt + dX_c + g dt^2/2, V += dV_c + g dt.
// Each table method is a SchemeInfo row of family "table" in schemes.cpp
// whose coefficients are a TableMethod (an alternative of `Coefficients`);
// the visitor of engine.cpp calls kernel_table (table_kernel.cpp) for it.
// Episodes, samples, blow-up checks, restarts and the observer come from the
// driver unchanged.
#pragma once
#include "dem/system.hpp"

#include <concepts>
#include <stdexcept>

namespace demlab::dem {

template <class S, class Sys>
concept Stepper = requires(S s, const Sys& sys, State& st, double dt) {
    s.reset(sys, st);
    s.step(sys, st, dt);
};

/// Newton's method did not converge within the iteration cap (or produced
/// a non-finite update). x, v: the last iterate, for naming the bodies.
struct NewtonFailure : std::runtime_error {
    int iterations;
    double update;    // max-norm of the last update, m/s
    double tolerance; // the bound it had to meet, m/s
    std::vector<Vec3> x, v;
    NewtonFailure(int it, double upd, double tol, std::vector<Vec3> xs, std::vector<Vec3> vs)
        : std::runtime_error("Newton failure"), iterations(it), update(upd), tolerance(tol),
          x(std::move(xs)), v(std::move(vs)) {}
};

} // namespace demlab::dem
