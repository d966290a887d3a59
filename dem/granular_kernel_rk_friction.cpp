// Many-body kernels of the Runge-Kutta family (fe, rk2, rk4) on frictional
// scenes.
#include "dem/granular_generic_friction.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/steppers_onestep.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_rk(ManyRun<W, ForceEnd, Periodic, true>& run, const ButcherTableau& t) {
    RungeKutta<ManyFrictionAdapter<W, ForceEnd, Periodic>> stepper(t, 2 * run.B.nfree);
    return run_generic_friction(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P)                                                                \
    template ManyResult many_rk<W, F, P>(ManyRun<W, F, P, true>&, const ButcherTableau&);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
