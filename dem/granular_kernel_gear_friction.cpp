// Many-body kernels of Gear's predictor-corrector on frictional scenes. The
// corrector's coefficients: the velocity variant unless the option names
// the position one, since the rotation and the springs are driven by
// velocities (the slip velocity) whatever the normal law.
#include "dem/granular_generic_friction.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/stepper_gear.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_gear(ManyRun<W, ForceEnd, Periodic, true>& run, const GearCoefficients& c) {
    const bool velocity = run.opt.gear_variant != GearVariant::position;
    GearStepper<ManyFrictionAdapter<W, ForceEnd, Periodic>> stepper(
        velocity ? c.velocity : c.position, run.opt.startup, 2 * run.B.nfree);
    return run_generic_friction(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P)                                                                \
    template ManyResult many_gear<W, F, P>(ManyRun<W, F, P, true>&, const GearCoefficients&);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
