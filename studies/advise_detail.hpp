// Internal parts of `demlab advise` shared between its files.
#pragma once
#include "studies/advise.hpp"

#include <cstddef>
#include <vector>

namespace demlab::studies::advise::detail {

/// In a per-contact or per-rule index of types: a rule that covers no body.
inline constexpr std::size_t no_type = static_cast<std::size_t>(-1);

/// The pilot run (advise_pilot.cpp): the scene (calibrated) with verlet at
/// t_c/50 within opt.pilot_budget particle-steps; every episode's impact
/// speed goes to types[index[its contact or rule]], sorted.
Pilot pilot_run(const Scene& scene, std::vector<ContactType>& types,
                const std::vector<std::size_t>& index, const AdviseOptions& opt);

} // namespace demlab::studies::advise::detail
