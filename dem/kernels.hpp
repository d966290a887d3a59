// The kernels: one function template per scheme family, explicitly
// instantiated for every law pack in its own kernel_<family>.cpp (so the
// families compile in parallel). A law pack is the set of law types one
// System is compiled for: none, one of the five kernel law types, or all
// five (mixed scenes). Hertz runs in PowerLaw's kernel (kernel_law, laws.hpp).
#pragma once
#include "dem/driver.hpp"
#include "dem/schemes.hpp"

namespace demlab::dem {

template <class... Ls>
Result kernel_rk(const RunSetup& rs, const ButcherTableau& t);
template <class... Ls>
Result kernel_splitting(const RunSetup& rs, const KickDriftKick& c);
template <class... Ls>
Result kernel_adams(const RunSetup& rs, Adams m);
template <class... Ls>
Result kernel_bdf(const RunSetup& rs, Bdf m);
template <class... Ls>
Result kernel_gear(const RunSetup& rs, const GearCoefficients& c);

template <class... Ls>
struct LawPack {};
using MixedLaws = LawPack<Linear, PowerLaw, Tsuji, KuwabaraKono, General>;

template <class L, class... Ls>
consteval bool in_mixed(LawPack<Ls...>) {
    return (std::is_same_v<L, Ls> || ...);
}
template <class... Ls>
consteval bool mixed_covers(const std::variant<Ls...>*) {
    return (in_mixed<kernel_law_t<Ls>>(MixedLaws{}) && ...);
}
static_assert(mixed_covers(static_cast<const Law*>(nullptr)),
              "dem/kernels.hpp: a law's kernel type must be in MixedLaws and in "
              "DEMLAB_FOR_EACH_LAW_PACK (alone and in the mixed pack)");

} // namespace demlab::dem

// X(args) for every law pack; used by the kernel files for instantiation.
#define DEMLAB_FOR_EACH_LAW_PACK(X)                                                                \
    X()                                                                                            \
    X(Linear)                                                                                      \
    X(PowerLaw)                                                                                    \
    X(Tsuji) X(KuwabaraKono) X(General) X(Linear, PowerLaw, Tsuji, KuwabaraKono, General)
