// Many-body kernels of the backward-difference family (bd1, bd2, bd4), with
// the sparse Newton solve of granular_newton.hpp.
#include "dem/granular_generic.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/steppers_bdf.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_bdf(ManyRun<W, ForceEnd, Periodic>& run, Bdf m) {
    BdfStepper<ManyAdapter<W, ForceEnd, Periodic>> stepper(m, run.opt.startup, run.opt.newton_tol,
                                                           run.opt.newton_max_iter, run.B.n);
    return run_generic(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P) template ManyResult many_bdf<W, F, P>(ManyRun<W, F, P>&, Bdf);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
