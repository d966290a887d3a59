// The scales the reference solver can resolve in double precision, checked
// before anything is integrated (docs/reference-solver.md, "Scales").
#pragma once
#include "common/scene.hpp"

namespace demlab::reference {

/// Below these the solve is refused (NumericalError, exit 3):
/// a contact's collision time below min_collision_time_ratio x end_time
/// (CVODE locates a root only to 100 eps x the time since its restart, up
/// to 2.2e-14 end_time: 2% of such a contact; an episode's duration is a
/// difference of two absolute times, resolved only to eps end_time / t_c =
/// 2.2e-4 there), and a maximum overlap below min_overlap_ratio x the sum of
/// the radii (the mode decisions take |overlap| <= 8 eps R as 0 and the
/// overlap's basis starts from R - distance, rounded to eps R: above 1e-3
/// of such an overlap).
inline constexpr double min_collision_time_ratio = 1e-12;
inline constexpr double min_overlap_ratio = 1e-12;

/// Throws NumericalError naming the first contact (its bodies), the scale
/// (the closed-form estimate at the pair's impact speed bound, speed_bound)
/// and the bound it misses. Contacts that cannot be reached (speed bound 0)
/// are not checked.
void check_scales(const Scene& scene);

} // namespace demlab::reference
