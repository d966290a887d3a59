// The runs of `demlab study zhang-whiten` (studies/zhang_whiten.hpp).
#include "studies/zhang_whiten.hpp"

#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "dem/table_run.hpp"
#include "reference/solver.hpp"
#include "reference/table_cache.hpp"
#include "studies/stats.hpp"
#include "studies/tables_for.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

namespace demlab::studies::zw {
namespace {

// Steps of the classic ladders: the paper's steps and those between, down to
// where force summation reaches the table method's accuracy.
const std::vector<double> ladder_1 = {0.1,  0.05, 0.02, 0.01, 0.005, 0.002, 0.001,
                                      5e-4, 2e-4, 1e-4, 5e-5, 2e-5,  1e-5};
const std::vector<double> ladder_2 = {1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5, 5e-6, 2e-6};

double now() {
    using clock = std::chrono::steady_clock;
    return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

// The study's options (table step of the run, accuracy, cache) as the plan
// of studies::tables_for.
std::shared_ptr<const table::TableSet> run_tables(const Scene& scene, const Run& run,
                                                  const Options& opt) {
    reference::TablePlan plan;
    plan.table_dt = run.table_dt;
    plan.accuracy = opt.accuracy;
    plan.cache_dir = opt.table_cache;
    plan.verbose = opt.verbose;
    return studies::tables_for(scene, run.method, run.dt, plan);
}

void record_tables(Run& run, const table::TableSet& ts) {
    run.table_build_s = ts.build_seconds;
    run.table_stored_build_s = 0;
    run.table_accuracy = 0;
    for (const auto& t : ts.motion) {
        if (!t) continue;
        run.table_stored_build_s += t->build_seconds;
        run.table_accuracy = std::max(run.table_accuracy, t->accuracy());
    }
    for (const auto& c : ts.curves) {
        if (!c) continue;
        run.table_stored_build_s += c->build_seconds;
        run.table_accuracy = std::max(run.table_accuracy, c->interp_error);
    }
}

// Heights and errors against time, one column per moving body.
void keep_series(Run& run, const Scene& scene, const Result& r, const Result& ref) {
    const Trajectory& tr = r.trajectory;
    run.t = tr.t;
    run.y.clear();
    run.error.clear();
    for (std::size_t b = 0; b < tr.bodies(); ++b) {
        if (scene.bodies[b].fixed()) continue;
        std::vector<double> y, e;
        for (std::size_t s = 0; s < tr.samples(); ++s) {
            y.push_back(tr.pos(s, b)[1]);
            e.push_back(tr.pos(s, b)[1] - interpolate_position(ref.trajectory, b, tr.t[s])[1]);
        }
        run.y.push_back(std::move(y));
        run.error.push_back(std::move(e));
    }
}

void measure(Run& run, const Example& ex, const Options& opt) {
    run.outcome = run_guarded([&](PointOutcome& o) {
        dem::Options eo;
        eo.method = run.method;
        eo.dt = run.dt;
        eo.table_warnings = false; // collected in run.warnings
        if (is_table_method(run.method)) {
            eo.tables = run_tables(ex.scene, run, opt);
            record_tables(run, *eo.tables);
            run.warnings =
                dem::check_tables(ex.scene, run.dt, *eo.tables, dem::table_uses_curves(run.method));
        }
        std::vector<double> walls;
        Result r;
        // At least `repeats` timings, more for short runs (until 0.2 s of
        // runs or 200 repeats), one for a run over a second.
        double total = 0;
        for (int k = 0; k < 200; ++k) {
            r = dem::run(ex.scene, eo);
            walls.push_back(r.cost.wall_s);
            total += r.cost.wall_s;
            if (r.cost.wall_s > 1.0 || (k + 1 >= std::max(1, opt.repeats) && total > 0.2)) break;
        }
        run.wall_s = median(walls);
        run.steps = r.cost.steps;
        run.force_evals = r.cost.force_evals;
        run.jacobian_evals = r.cost.jacobian_evals;
        run.errors = score(r, ex.reference);
        const std::vector<double> e = error_series(r, ex.reference);
        run.max_error = 0;
        run.max_error_before = 0;
        for (std::size_t s = 0; s < e.size(); ++s) {
            run.max_error = std::max(run.max_error, e[s]);
            if (!(r.trajectory.t[s] >= ex.t_multiple))
                run.max_error_before = std::max(run.max_error_before, e[s]);
        }
        if (!std::isfinite(run.max_error))
            o.fail(PointStatus::non_finite, "the position error is not finite");
        if (run.role != "ladder") keep_series(run, ex.scene, r, ex.reference);
    });
}

// Timing sensitivity of the reference after the multiple contact: move the
// first body's start up by the perturbation and compare.
void sensitivity(Example& ex) {
    if (!std::isfinite(ex.t_multiple)) return;
    Scene moved = ex.scene;
    moved.bodies[0].x[1] += ex.perturbation;
    const Result r = reference::solve(moved, reference::Options{});
    const std::vector<double> e = error_series(r, ex.reference);
    double after = 0;
    for (std::size_t s = 0; s < e.size(); ++s)
        if (r.trajectory.t[s] >= ex.t_multiple) after = std::max(after, e[s]);
    ex.sensitivity = after / ex.perturbation;
}

// The cost of method m at exactly `target` error, interpolated log-log
// between the two ladder runs that bracket it (no extrapolation: NaN when
// no run of m is at least as accurate; the coarsest run when all are).
struct AtError {
    double wall = nan, evals = nan;
};
AtError at_error(const Example& ex, const std::string& m, double target,
                 double (*err)(const Example&, const Run&)) {
    std::vector<const Run*> rs;
    for (const Run& r : ex.runs)
        if (r.method == m && !r.failed() && r.role != "fig9" && err(ex, r) > 0) rs.push_back(&r);
    std::sort(rs.begin(), rs.end(), [](const Run* a, const Run* b) { return a->dt > b->dt; });
    auto evals = [](const Run* r) {
        return static_cast<double>(r->force_evals + r->jacobian_evals);
    };
    for (std::size_t i = 0; i < rs.size(); ++i) {
        if (err(ex, *rs[i]) > target) continue;
        if (i == 0) return {rs[0]->wall_s, evals(rs[0])};
        const Run *c = rs[i - 1], *f = rs[i];
        const double w = std::log(target / err(ex, *c)) / std::log(err(ex, *f) / err(ex, *c));
        auto lerp = [w](double a, double b) { return std::exp(std::log(a) + w * std::log(b / a)); };
        return {lerp(c->wall_s, f->wall_s), lerp(evals(c), evals(f))};
    }
    return {};
}

double err_of(const Example& ex, const Run& r) {
    return std::isfinite(ex.t_multiple) ? r.max_error_before : r.max_error;
}

Comparison compare(const Example& ex, const Run& t, const std::string& against) {
    Comparison c;
    c.against = against.empty() ? "every classic scheme" : against;
    c.table_method = t.method;
    c.table_dt = t.dt;
    c.table_error = err_of(ex, t);
    c.table_wall_s = t.wall_s;
    c.table_build_s = t.table_stored_build_s;
    c.table_evals = t.force_evals;
    // Measured: the cheapest run (wall time) at least as accurate.
    const Run* best = nullptr;
    for (const Run& r : ex.runs) {
        if (r.failed() || is_table_method(r.method) || r.role == "fig9") continue;
        if (!against.empty() && r.method != against) continue;
        if (!(err_of(ex, r) <= c.table_error)) continue;
        if (!best || r.wall_s < best->wall_s) best = &r;
    }
    // Interpolated to the table's error exactly, per method; the cheapest.
    std::vector<std::string> methods;
    if (!against.empty())
        methods.push_back(against);
    else
        for (const dem::SchemeInfo& s : dem::schemes())
            methods.emplace_back(s.name);
    for (const std::string& m : methods) {
        const AtError a = at_error(ex, m, c.table_error, err_of);
        if (std::isfinite(a.wall) && !(a.wall >= c.interp_wall_s)) {
            c.interp_method = m;
            c.interp_wall_s = a.wall;
            c.interp_evals = a.evals;
        }
    }
    if (std::isfinite(c.interp_wall_s)) {
        c.ratio_wall_interp = c.interp_wall_s / t.wall_s;
        c.ratio_evals_interp = c.interp_evals / static_cast<double>(t.force_evals);
    }
    if (!best) {
        c.classic_method = against.empty() ? "" : against;
        return c;
    }
    c.classic_method = best->method;
    c.classic_dt = best->dt;
    c.classic_error = err_of(ex, *best);
    c.classic_wall_s = best->wall_s;
    c.classic_evals = best->force_evals + best->jacobian_evals;
    c.ratio_wall = best->wall_s / t.wall_s;
    c.ratio_wall_with_build = best->wall_s / (t.wall_s + t.table_stored_build_s);
    c.ratio_evals = static_cast<double>(c.classic_evals) / static_cast<double>(t.force_evals);
    return c;
}

} // namespace

std::vector<Run> plan_runs(int example, bool classic) {
    std::vector<Run> runs;
    auto add = [&](const std::string& m, double dt, const std::string& role, double tdt = 0) {
        Run r;
        r.method = m;
        r.dt = dt;
        r.table_dt = tdt;
        r.role = role;
        runs.push_back(r);
    };
    const bool one = example == 1;
    for (double dt : one ? std::vector<double>{0.1, 0.01, 0.001} : std::vector<double>{0.001})
        add("table", dt, "paper");
    for (double dt : one ? std::vector<double>{0.1, 0.01, 0.001} : std::vector<double>{0.001})
        add("table-curve", dt, "curve");
    // Not in the paper: gravity split symmetrically around the table step.
    for (double dt : one ? std::vector<double>{0.1, 0.01, 0.001} : std::vector<double>{0.001})
        add("table-strang", dt, "strang");
    // Their Fig. 9: a run step smaller than the table step.
    if (one) add("table", 0.005, "fig9", 0.01);
    for (double dt : one ? std::vector<double>{0.1, 0.01, 0.001, 1e-4} : std::vector<double>{1e-5})
        add("fe", dt, "paper");
    if (!classic) return runs;
    for (const dem::SchemeInfo& s : dem::schemes())
        for (double dt : one ? ladder_1 : ladder_2) {
            const bool dup = std::any_of(runs.begin(), runs.end(), [&](const Run& r) {
                return r.method == s.name && r.dt == dt;
            });
            if (!dup) add(std::string(s.name), dt, "ladder");
        }
    return runs;
}

double first_multiple_contact(const Result& ref) {
    double first = nan;
    const auto& eps = ref.episodes;
    auto bodies_of = [&](const Episode& e) {
        return std::pair<int, int>{e.pair.a, e.pair.wall ? -1 : e.pair.b};
    };
    for (std::size_t i = 0; i < eps.size(); ++i)
        for (std::size_t j = i + 1; j < eps.size(); ++j) {
            if (eps[i].pair == eps[j].pair) continue;
            const auto [a1, b1] = bodies_of(eps[i]);
            const auto [a2, b2] = bodies_of(eps[j]);
            const bool share = a1 == a2 || a1 == b2 || (b1 >= 0 && (b1 == a2 || b1 == b2));
            if (!share) continue;
            const double end_i = std::isfinite(eps[i].separation) ? eps[i].separation : INFINITY;
            const double end_j = std::isfinite(eps[j].separation) ? eps[j].separation : INFINITY;
            const double start = std::max(eps[i].onset, eps[j].onset);
            if (start < std::min(end_i, end_j) && !(start >= first)) first = start;
        }
    return first;
}

std::vector<double> error_series(const Result& run, const Result& ref) {
    const Trajectory& tr = run.trajectory;
    std::vector<double> e(tr.samples(), 0.0);
    for (std::size_t s = 0; s < tr.samples(); ++s)
        for (std::size_t b = 0; b < tr.bodies(); ++b)
            e[s] = std::max(
                e[s], (tr.pos(s, b) - interpolate_position(ref.trajectory, b, tr.t[s])).norm());
    return e;
}

StudyResult run_study(const Options& opt) {
    namespace fs = std::filesystem;
    StudyResult out;
    for (int n : opt.examples) {
        if (n != 1 && n != 2)
            throw InputError(fmt::format("--example: expected 1 or 2, got {}", n));
        Example ex;
        ex.number = n;
        const fs::path dir = opt.scenes_dir.empty() ? std::string("data/scenes") : opt.scenes_dir;
        ex.scene_file = (dir / fmt::format("zhang_whiten_{}.toml", n)).string();
        if (!fs::exists(ex.scene_file))
            throw InputError(fmt::format("--scenes: {} not found (run from the project folder or "
                                         "give --scenes)",
                                         ex.scene_file));
        ex.scene = read_scene(ex.scene_file);
        ex.envelope = n == 1 ? 0.02 : 0.04;
        const double t0 = now();
        ex.reference = reference::solve(ex.scene, reference::Options{});
        ex.reference_wall_s = now() - t0;
        ex.t_multiple = first_multiple_contact(ex.reference);
        sensitivity(ex);
        ex.runs = plan_runs(n, opt.classic);
        std::size_t k = 0;
        for (Run& r : ex.runs) {
            if (opt.verbose)
                fmt::print(stderr, "zhang-whiten: example {} run {}/{}: {} dt {:g}\n", n, ++k,
                           ex.runs.size(), r.method, r.dt);
            measure(r, ex, opt);
        }
        for (const Run& r : ex.runs)
            if (is_table_method(r.method) && r.role != "fig9" && !r.failed()) {
                ex.comparisons.push_back(compare(ex, r, "fe"));
                if (opt.classic) ex.comparisons.push_back(compare(ex, r, ""));
            }
        out.examples.push_back(std::move(ex));
    }
    write_outputs(opt, out);
    return out;
}

} // namespace demlab::studies::zw
