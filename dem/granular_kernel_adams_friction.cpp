// Many-body kernels of the Adams family (ab2, ab4, abm4) on frictional
// scenes.
#include "dem/granular_generic_friction.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/steppers_adams.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_adams(ManyRun<W, ForceEnd, Periodic, true>& run, Adams m) {
    AdamsStepper<ManyFrictionAdapter<W, ForceEnd, Periodic>> stepper(m, run.opt.startup,
                                                                     2 * run.B.nfree);
    return run_generic_friction(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P)                                                                \
    template ManyResult many_adams<W, F, P>(ManyRun<W, F, P, true>&, Adams);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
