// The many-body run of a scene whose stiffnesses vary per pair (a model rule
// over several radii, ContactRule::per_pair_radius) on a splitting scheme:
// the law PerPairTsuji, compiled once per friction like the generic families
// (the force-end clamp always on, its floor this run's, and the periodic
// images always applied; the same bits as loops compiled for the scene's own
// end rule and periodicity): two instantiations of the splitting loop in all.
#include "dem/granular_typed.hpp"

namespace demlab::dem::granular_detail {

ManyResult run_per_pair(const Scene& scene, const ManyOptions& opt, const SampleSink& sink,
                        const RuleTables& rt, const KickDriftKick& kdk, long nsteps,
                        bool force_end) {
    const double floor = force_end ? 0.0 : -INFINITY;
    if (scene.frictional()) {
        ManyRun<PerPairTsuji, true, true, true> run(scene, opt, sink, rt, nsteps);
        run.e.force_floor = floor;
        return run_splitting(run, kdk);
    }
    ManyRun<PerPairTsuji, true, true> run(scene, opt, sink, rt, nsteps);
    run.e.force_floor = floor;
    return run_splitting(run, kdk);
}

} // namespace demlab::dem::granular_detail
