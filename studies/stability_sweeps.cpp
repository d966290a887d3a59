// Sections 1-3 of `demlab stability`: robustness at a = 2, 3, 5, 9, the
// stability limits, and the parameter sweeps against closed forms and the
// reference solver (studies/stability.hpp).
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/scene.hpp"
#include "reference/solver.hpp"
#include "studies/danby_collision.hpp"
#include "studies/stability.hpp"
#include "studies/sweep.hpp"
#include "studies/tradeoff.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace demlab::studies::stability {
namespace {

std::vector<std::string> methods_of(const Options& opt) {
    return opt.methods.empty() ? all_methods() : opt.methods;
}

Collision linear(const std::string& name, double k, double zeta, EndRule end, double m = 1,
                 double v = 1) {
    return {name, Linear{k, 2 * zeta * std::sqrt(m * k), end}, m, 1.0, v, 0};
}
Collision power(const std::string& name, double alpha, double v = danby::impact_speed,
                double k = danby::stiffness, double ratio = 0) {
    return {name,
            alpha == 1.5 ? Law(Hertz{k, EndRule::overlap})
                         : Law(PowerLaw{k, alpha, EndRule::overlap}),
            danby::particle_mass(),
            danby::radius_p,
            v,
            ratio};
}

/// zeta of the linear law for restitution e with end rule `end` (bisection
/// on the closed form, which decreases with zeta).
double zeta_for(double e, EndRule end) {
    if (e >= 1) return 0;
    double lo = 0, hi = end == EndRule::overlap ? 1.0 : 1e3;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (closed_form::linear_restitution(1, 1, 2 * mid, end) > e ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double rel(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

void fill_errors(Row& row) {
    const Outcome& o = row.outcome;
    if (!o.ok()) return;
    row.err_restitution = rel(o.restitution, row.restitution_ref);
    row.err_max_overlap = rel(o.max_overlap, row.max_overlap_ref);
    row.err_duration = rel(o.duration, row.duration_ref);
}

// The reference solver on the collision, against the closed form. Fills
// ref with the values the engine rows are scored against.
Row reference_row(const std::string& section, const Collision& c, Exact& ref) {
    Row row;
    row.section = section;
    row.case_name = c.name;
    row.method = "reference";
    const Exact ex = collision_exact(c);
    row.restitution_ref = ex.restitution;
    row.max_overlap_ref = ex.max_overlap;
    row.duration_ref = ex.duration;
    row.ref_source = "closed form";
    ref = ex;
    try {
        const Scene s = collision_scene(c);
        const auto t0 = std::chrono::steady_clock::now();
        const Result r = reference::solve(s, reference::Options{});
        row.outcome.wall_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        row.outcome.finite = outputs_finite(r);
        row.outcome.episodes = static_cast<int>(r.episodes.size());
        row.outcome.steps = r.cost.rhs_evals;
        if (r.episodes.empty()) throw NumericalError("the reference solver found no contact");
        const Episode& e = r.episodes[0];
        row.outcome.restitution = e.restitution;
        row.outcome.max_overlap = e.max_overlap;
        row.outcome.duration = e.duration();
        if (!std::isfinite(ex.restitution)) {
            ref.restitution = e.restitution;
            ref.max_overlap = e.max_overlap;
            ref.duration = e.duration();
            row.ref_source = "reference solver";
        }
        fill_errors(row);
    } catch (const std::exception& e) {
        row.outcome.status = "numerical-error";
        row.outcome.message = e.what();
    }
    return row;
}

struct SweepCase {
    std::string section;
    Collision c;
};

std::vector<SweepCase> sweep_cases() {
    std::vector<SweepCase> out;
    for (double ratio : {1.0, 1e3, 1e6, 1e10, 1e15, 1e20}) {
        out.push_back({"mass-ratio", power(fmt::format("hertz m_b/m_a={:g}", ratio), 1.5,
                                           danby::impact_speed, danby::stiffness, ratio)});
    }
    out.push_back({"mass-ratio", power("hertz immovable body", 1.5, danby::impact_speed,
                                       danby::stiffness, infinite_mass)});
    out.push_back({"mass-ratio", power("hertz wall", 1.5)});
    for (int d = -4; d <= 5; ++d)
        out.push_back({"speed", power(fmt::format("hertz v=1e{}", d), 1.5, std::pow(10.0, d))});
    for (double k : {1.0, 1e3, 1e6, 1e9, 1e12})
        out.push_back(
            {"stiffness", linear(fmt::format("linear k={:g}", k), k, 0, EndRule::overlap)});
    for (double k : {1e8, 1e12})
        out.push_back(
            {"stiffness", power(fmt::format("hertz k={:g}", k), 1.5, danby::impact_speed, k)});
    for (EndRule end : {EndRule::overlap, EndRule::force})
        for (double e : {0.01, 0.1, 0.5, 0.9, 1.0}) {
            const double z = zeta_for(e, end);
            out.push_back({"restitution",
                           linear(fmt::format("linear e={:g} end={} (zeta={:.4g})", e,
                                              end == EndRule::overlap ? "overlap" : "force", z),
                                  1e4, z, end)});
        }
    for (double alpha : {0.5, 1.0, 1.5, 2.0, 2.5})
        out.push_back({"alpha", power(fmt::format("power alpha={:g}", alpha), alpha)});
    return out;
}

} // namespace

std::vector<Row> sweeps(const Options& opt) {
    const auto cases = sweep_cases();
    const auto methods = methods_of(opt);
    const std::size_t per = methods.size() + 1;
    std::vector<Row> rows(cases.size() * per);
    // The references first (the engine rows are scored against them).
    std::vector<Exact> refs(cases.size());
    parallel_for(
        cases.size(),
        [&](std::size_t i) {
            rows[i * per] = reference_row(cases[i].section, cases[i].c, refs[i]);
        },
        "stability: sweep references", opt.threads);
    parallel_for(
        cases.size() * methods.size(),
        [&](std::size_t j) {
            const std::size_t i = j / methods.size(), k = j % methods.size();
            Row& row = rows[i * per + 1 + k];
            row.section = cases[i].section;
            row.case_name = cases[i].c.name;
            row.method = methods[k];
            row.a = opt.sweep_a;
            row.dt = collision_time(cases[i].c) / opt.sweep_a;
            row.restitution_ref = refs[i].restitution;
            row.max_overlap_ref = refs[i].max_overlap;
            row.duration_ref = refs[i].duration;
            row.ref_source = rows[i * per].ref_source;
            row.outcome = run_collision(cases[i].c, methods[k], opt.sweep_a);
            fill_errors(row);
        },
        "stability: sweeps", opt.threads);
    return rows;
}

std::vector<Row> robustness(const Options& opt) {
    std::vector<Collision> colls = {
        linear("linear elastic", 1, 0, EndRule::overlap),
        linear("linear e=0.5 end=overlap", 1, zeta_for(0.5, EndRule::overlap), EndRule::overlap),
        linear("linear e=0.5 end=force", 1, zeta_for(0.5, EndRule::force), EndRule::force),
        power("hertz (danby elastic)", 1.5),
        {"tsuji a=0.4", Tsuji{2000, 0.4, EndRule::overlap}, 40, 1, 5, 0},
        {"kuwabara-kono c=16.7", KuwabaraKono{danby::stiffness, 16.7, EndRule::overlap},
         danby::particle_mass(), danby::radius_p, danby::impact_speed, 0},
    };
    std::vector<Scene> scenes;
    for (const char* name : {"danby_elastic", "danby_damped", "zhang_whiten_1", "zhang_whiten_2"}) {
        const auto path = std::filesystem::path(opt.scenes_dir) / (std::string(name) + ".toml");
        if (!std::filesystem::exists(path))
            throw InputError(fmt::format("--scenes: '{}' not found (run from the repository "
                                         "root or give --scenes DIR)",
                                         path.string()));
        scenes.push_back(reference::calibrate(read_scene(path.string()), reference::Options{}));
    }
    const auto methods = methods_of(opt);
    const std::size_t ncase = colls.size() + scenes.size();
    const std::size_t n = ncase * methods.size() * opt.a_values.size();
    std::vector<Row> rows(n);
    parallel_for(
        n,
        [&](std::size_t j) {
            const std::size_t ia = j % opt.a_values.size();
            const std::size_t im = (j / opt.a_values.size()) % methods.size();
            const std::size_t ic = j / (opt.a_values.size() * methods.size());
            Row& row = rows[j];
            row.section = "robustness";
            row.method = methods[im];
            row.a = opt.a_values[ia];
            if (ic < colls.size()) {
                const Collision& c = colls[ic];
                row.case_name = c.name;
                row.dt = collision_time(c) / row.a;
                const Exact ex = collision_exact(c);
                row.restitution_ref = ex.restitution;
                row.max_overlap_ref = ex.max_overlap;
                row.duration_ref = ex.duration;
                row.ref_source = "closed form";
                row.outcome = run_collision(c, row.method, row.a);
                fill_errors(row);
            } else {
                const Scene& s = scenes[ic - colls.size()];
                row.case_name = "scene " + s.name;
                row.dt = collision_time_estimate(s) / row.a;
                row.outcome = run_scene(s, row.method, row.dt);
            }
        },
        "stability: a = 2, 3, 5, 9", opt.threads);
    return rows;
}

std::vector<Limit> limits(const Options& opt) {
    std::vector<LimitCase> cases;
    cases.push_back({"oscillator elastic (linear, persistent)", true, {}, {0, 100}, true});
    cases.push_back({"oscillator zeta=0.05 (linear, persistent)", true, {}, {0.05, 100}, false});
    cases.push_back({"collision linear elastic",
                     false,
                     linear("linear elastic", 1, 0, EndRule::overlap),
                     {},
                     false});
    cases.push_back({"collision linear e=0.5",
                     false,
                     linear("linear e=0.5", 1, zeta_for(0.5, EndRule::overlap), EndRule::overlap),
                     {},
                     false});
    cases.push_back({"collision hertz elastic", false, power("hertz", 1.5), {}, false});
    cases.push_back({"collision tsuji a=0.4",
                     false,
                     {"tsuji a=0.4", Tsuji{2000, 0.4, EndRule::overlap}, 40, 1, 5, 0},
                     {},
                     false});
    auto methods = methods_of(opt);
    // The motion table costs seconds per step: bisected on the collisions
    // only through table-curve (same increments, read from the curve).
    std::erase(methods, "table");
    std::vector<Limit> out(cases.size() * methods.size());
    parallel_for(
        out.size(),
        [&](std::size_t j) {
            out[j] = find_limit(cases[j / methods.size()], methods[j % methods.size()], opt.limits);
        },
        "stability: limits", opt.threads);
    return out;
}

} // namespace demlab::studies::stability
