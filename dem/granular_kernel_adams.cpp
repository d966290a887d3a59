// Many-body kernels of the Adams family (ab2, ab4, abm4).
#include "dem/granular_generic.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/steppers_adams.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_adams(ManyRun<W, ForceEnd, Periodic>& run, Adams m) {
    AdamsStepper<ManyAdapter<W, ForceEnd, Periodic>> stepper(m, run.opt.startup, run.B.n);
    return run_generic(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P)                                                                \
    template ManyResult many_adams<W, F, P>(ManyRun<W, F, P>&, Adams);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
