// The pieces of the continuous tangential contact (the dt -> 0 limit of
// common/friction.hpp's update; docs/friction-reference.md) that both
// frictional references use: the one oblique impact in a plane
// (oblique_model) and the contacts of the many-body reference's clusters
// (hybrid_friction). Scalars only, so that the plane's signed spring and the
// 3-D spring vector read the same law.
#pragma once
#include "common/friction.hpp"
#include "common/laws.hpp"

namespace demlab::reference::tangential {

/// The normal law's force F(x, v) (may be < 0: a damped law near its end).
double normal_force(const Law& law, double x, double v, double m);

/// The trial force's magnitude and the Coulomb bound a moment delta after
/// onset, from the leading terms (x = vn delta, spring = |vt| delta): the
/// contact slips from onset when trial > bound. Both vanish at onset; their
/// ratio has a limit (or one vanishes faster), which delta = 1e-9 contact
/// times resolves.
struct OnsetTrial {
    double trial; // |kt(x) vt delta + gamma(x) vt|
    double bound; // mu max(F, 0)
};
OnsetTrial at_onset(const Law& law, const Friction& fr, double m, double vn, double vt_abs,
                    double delta);

/// dL/dt of the slip limit L = mu Fn / kt(x) (Fn = max(F, 0)), with Fn' =
/// F_x v + F_v xdd and kt' = kt v / (2 sqrt x) (mindlin) or 0 (linear); x is
/// kept above 1e-30 R so that the quotient stays finite at onset (it has a
/// finite limit for the Hertz-Mindlin pair).
double limit_rate(const Law& law, const Friction& fr, double x, double v, double xdd, double m,
                  double R);

} // namespace demlab::reference::tangential
