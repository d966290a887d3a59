// Many-body kernels of Gear's predictor-corrector. The corrector's
// coefficients: the velocity variant when a rule's law is damped (unless
// the option names one), as in the few-body engine.
#include "dem/granular_generic.hpp"
#include "dem/granular_kernels.hpp"
#include "dem/stepper_gear.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_gear(ManyRun<W, ForceEnd, Periodic>& run, const GearCoefficients& c) {
    bool damped = false;
    for (const ContactRule& r : run.scene.rules)
        damped = damped || is_damped(r.law);
    const GearVariant v = run.opt.gear_variant;
    const bool velocity = v == GearVariant::velocity || (v == GearVariant::automatic && damped);
    GearStepper<ManyAdapter<W, ForceEnd, Periodic>> stepper(velocity ? c.velocity : c.position,
                                                            run.opt.startup, run.B.n);
    return run_generic(run, stepper);
}

#define DEMLAB_INSTANTIATE(W, F, P)                                                                \
    template ManyResult many_gear<W, F, P>(ManyRun<W, F, P>&, const GearCoefficients&);
DEMLAB_FOR_EACH_MANY_GENERIC(DEMLAB_INSTANTIATE)
#undef DEMLAB_INSTANTIATE

} // namespace demlab::dem
