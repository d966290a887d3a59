// The many-body run's score against a reference folder (run_many_score.hpp).
#include "cli/run_many_score.hpp"

#include "common/budget.hpp"
#include "common/errors.hpp"
#include "common/output.hpp"
#include "studies/many_score_output.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace demlab::cli {

studies::ManyFolder read_many_reference(const std::string& dir, const Scene& scene, double dt,
                                        double sample_dt) {
    studies::ManyFolder f = studies::read_many_folder(dir, scene);
    const auto& tref = f.record.result.trajectory.t;
    // the run's sample times: the step nearest each (dem/granular_run.hpp)
    const double sdt = sample_dt > 0 ? sample_dt : scene.sample_dt;
    const std::int64_t nsteps = count_of(scene.end_time, dt, "--dt (steps to end_time)");
    std::vector<double> trun;
    for (double t : sample_times(scene.end_time, sdt))
        trun.push_back(static_cast<double>(std::min<std::int64_t>(nsteps, std::llround(t / dt))) *
                       dt);
    std::size_t common = 0;
    for (double t : tref)
        common += std::any_of(trun.begin(), trun.end(), [t](double u) { return same_time(t, u); });
    if (common < tref.size()) {
        const double rs =
            f.summary.contains("solver") && f.summary["solver"].contains("sample_interval")
                ? f.summary["solver"]["sample_interval"].get<double>()
                : scene.sample_dt;
        throw InputError(fmt::format(
            "--dt {:g}: the run samples at the step nearest each sample time, and {} of the {} "
            "output times of the reference {} would not be among them; give a step that divides "
            "the reference's sample interval {:g} s and end_time {:g} s (e.g. --dt {:.6g}) and "
            "--sample {:g} (or none when it is the scene's)",
            dt, tref.size() - common, tref.size(), dir, rs, scene.end_time,
            rs / std::ceil(rs / dt - 1e-9), rs));
    }
    return f;
}

nlohmann::json write_many_score(const Scene& scene, const ManyRecord& run,
                                const studies::ManyFolder& ref, const std::string& out_dir,
                                std::string& line) {
    const ManyErrors e = score_many(scene, run, ref.record);
    write_file_atomic((std::filesystem::path(out_dir) / "error.csv").string(),
                      studies::many_error_csv(e));
    const std::string plot = studies::plot_many_errors(e, out_dir, scene.name);
    nlohmann::json j = studies::many_errors_json(e);
    j["plots"] = {"error.png", "observables.png"};
    if (!plot.empty()) j["plot_message"] = plot;
    // What the reference itself accepted only as a warning (--inaccuracy
    // warn) bounds what its score can say: carried into the score, and said.
    if (ref.summary.contains("solver") && ref.summary["solver"].contains("diagnostics") &&
        ref.summary["solver"]["diagnostics"].contains("warnings")) {
        j["reference_warnings"] = ref.summary["solver"]["diagnostics"]["warnings"];
        for (const auto& w : j["reference_warnings"])
            if (w.is_string()) fmt::print(stderr, "warning: reference: {}\n", w.get<std::string>());
    }
    line = fmt::format("; vs reference: position error {:.3g} m at the end, {:.3g} m at most "
                       "(overlap scale {:.3g} m reached at t = {}), growth rate {:.3g}/s; "
                       "{} episodes matched, {} unmatched in the run, {} in the reference; "
                       "kinetic energy {:.3g}, coordination {:.3g} (relative)",
                       e.summary.final_position, e.summary.max_position, e.overlap_scale,
                       std::isfinite(e.time_to_overlap_scale)
                           ? fmt::format("{:.4g} s", e.time_to_overlap_scale)
                           : std::string("never"),
                       e.growth_rate, e.match.pairs.size(), e.match.unmatched_run,
                       e.match.unmatched_reference, e.kinetic_rel, e.coordination_rel);
    return j;
}

} // namespace demlab::cli
