// Many-body kernels of the Runge-Kutta family (fe, rk2, rk4).
#include "dem/granular_generic.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/steppers_onestep.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_rk(ManyRun<W, ForceEnd, Periodic>& run, const ButcherTableau& t) {
    RungeKutta<ManyAdapter<W, ForceEnd, Periodic>> stepper(t, run.B.n);
    return run_generic(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P)                                                                \
    template ManyResult many_rk<W, F, P>(ManyRun<W, F, P>&, const ButcherTableau&);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
