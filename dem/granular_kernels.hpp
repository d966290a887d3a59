// The many-body kernels of the generic scheme families, one function
// template per family, each explicitly instantiated for every law type in
// its own granular_kernel_<family>.cpp (so the families compile in
// parallel), with ForceEnd and Periodic on: exact for every scene (the
// floor of the force-end clamp is a run's value, granular_forces.hpp
// EvalContext; a non-periodic axis has image 0). The splitting schemes
// run in granular_typed.hpp.
#pragma once
#include "dem/granular_run.hpp"
#include "dem/schemes.hpp"

namespace demlab::dem {

template <class W, bool ForceEnd, bool Periodic>
ManyResult many_rk(ManyRun<W, ForceEnd, Periodic>& run, const ButcherTableau& t);
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_adams(ManyRun<W, ForceEnd, Periodic>& run, Adams m);
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_bdf(ManyRun<W, ForceEnd, Periodic>& run, Bdf m);
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_gear(ManyRun<W, ForceEnd, Periodic>& run, const GearCoefficients& c);

// The same families on frictional scenes (granular_generic_friction.hpp:
// springs and angular velocities in the integrated state), one
// granular_kernel_<family>_friction.cpp each.
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_rk(ManyRun<W, ForceEnd, Periodic, true>& run, const ButcherTableau& t);
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_adams(ManyRun<W, ForceEnd, Periodic, true>& run, Adams m);
template <class W, bool ForceEnd, bool Periodic>
ManyResult many_gear(ManyRun<W, ForceEnd, Periodic, true>& run, const GearCoefficients& c);

} // namespace demlab::dem

// X(law, force_end, periodic) for every law type of the scene format.
#define DEMLAB_MANY_FOR_LAW(X, W)                                                                  \
    X(W, false, false) X(W, false, true) X(W, true, false) X(W, true, true)
#define DEMLAB_FOR_EACH_MANY(X)                                                                    \
    DEMLAB_MANY_FOR_LAW(X, Linear)                                                                 \
    DEMLAB_MANY_FOR_LAW(X, PowerLaw)                                                               \
    DEMLAB_MANY_FOR_LAW(X, Tsuji)                                                                  \
    DEMLAB_MANY_FOR_LAW(X, KuwabaraKono)                                                           \
    DEMLAB_MANY_FOR_LAW(X, General) DEMLAB_MANY_FOR_LAW(X, Hertz)

// X(law, true, true) for every law type: the generic families, compiled
// with the force-end clamp and the periodic images on for every scene
// (granular_typed.hpp, run_generic_typed).
#define DEMLAB_FOR_EACH_MANY_GENERIC(X)                                                            \
    X(Linear, true, true)                                                                          \
    X(PowerLaw, true, true)                                                                        \
    X(Tsuji, true, true) X(KuwabaraKono, true, true) X(General, true, true) X(Hertz, true, true)
