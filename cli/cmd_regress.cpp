// `demlab regress record|check|update`: accuracy regression cases as a
// user command (docs/regress.md). Exit status of check: 0 none regressed,
// 1 some regressed (or stale with --fail-stale), 2 bad golden file.
#include "cli/commands.hpp"
#include "common/budget.hpp"
#include "common/errors.hpp"
#include "common/output.hpp"
#include "studies/regress_run.hpp"
#include "studies/sweep.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace demlab::cli {
namespace {
using namespace demlab::studies::regress;

struct RecordArgs {
    std::string scene, method, out, cache = "out/cache/regress";
    double dt = 0;
    double rtol = ReferenceSettings{}.rtol;
    std::optional<double> tolerance, abs_tolerance;
    bool no_cache = false;
};

struct CheckArgs {
    std::vector<std::string> files;
    unsigned jobs = 0;
    std::string junit, json, cache = "out/cache/regress";
    bool verbose = false, no_cache = false, fail_stale = false;
};

std::string cache_dir(const std::string& dir, bool none) {
    return none ? std::string() : dir;
}

// The figure that decides most about the case, for the one-line summary.
void print_recorded(const Golden& g) {
    int capped = 0, unmeasured = 0;
    for (const Figure& f : g.figures) {
        capped += f.band.capped;
        unmeasured += !std::isfinite(f.value);
    }
    fmt::print("recorded {}: {} {} dt={} on {} ({} figures", g.file, g.scene_id, g.method, g.dt,
               g.scene_file(), g.figures.size());
    if (unmeasured) fmt::print(", {} not measurable", unmeasured);
    fmt::print(")\n");
    for (const Figure& f : g.figures)
        if (f.name.rfind("position.", 0) == 0)
            fmt::print("  {:<16} {:.4e} m  (reference error {:.1e}, band [{:.4e}, {:.4e}])\n",
                       f.name, f.value, f.reference_error, f.band.lo, f.band.hi);
    if (capped)
        fmt::print("  note: {} band(s) narrowed to the requested tolerance below the derived "
                   "width (the reference's own error may exceed them: tighten --rtol)\n",
                   capped);
}

void run_record(const RecordArgs& a) {
    RecordOptions o;
    o.scene = a.scene;
    o.method = a.method;
    o.dt = a.dt;
    o.reference.rtol = a.rtol;
    o.reference.atol = a.rtol * (ReferenceSettings{}.atol / ReferenceSettings{}.rtol);
    o.rule.tolerance = a.tolerance;
    o.rule.abs_tolerance = a.abs_tolerance;
    o.out = a.out;
    const Scene s = read_scene(a.scene);
    if (o.out.empty()) o.out = fmt::format("{}.{}.dt{}.json", s.name, a.method, a.dt);
    // Before the reference is solved: a golden case within the engine's
    // step budget (common/budget.hpp), like `run` without --max-steps.
    const std::int64_t steps = count_of(s.end_time, a.dt, "--dt (steps to end_time)");
    if (steps > default_max_steps)
        throw InputError(fmt::format("--dt {:g} s: {} steps to end_time {:g} s exceed the step "
                                     "budget of {} of a golden case",
                                     a.dt, steps, s.end_time, default_max_steps));
    ReferenceCache cache(cache_dir(a.cache, a.no_cache));
    Golden g;
    try {
        g = record(o, cache, "");
    } catch (const NumericalError& e) {
        throw NumericalError(
            e.kind(), fmt::format("regress record: not recorded, the run failed: {}", e.what()));
    }
    write_golden(g);
    print_recorded(g);
}

// --jobs given must be at least 1 (left out: all cores), and is capped as
// every thread count is (studies::checked_threads).
void check_jobs(const CLI::Option& opt, unsigned& jobs) {
    if (opt.count() > 0 && jobs < 1)
        throw InputError(fmt::format("--jobs: expected at least 1 (leave it out for all cores), "
                                     "got {}",
                                     jobs));
    jobs = studies::checked_threads(jobs, "--jobs");
}

std::vector<Golden> read_all(const std::vector<std::string>& files) {
    std::vector<Golden> cases;
    for (const auto& f : files)
        cases.push_back(read_golden(f));
    return cases;
}

void run_check(const CheckArgs& a) {
    const std::vector<Golden> cases = read_all(a.files); // bad file: InputError, exit 2
    ReferenceCache cache(cache_dir(a.cache, a.no_cache));
    CheckOptions o;
    o.jobs = a.jobs;
    const auto results = check(cases, cache, o);
    fmt::print("{}", table_text(results, a.verbose));
    if (!a.junit.empty()) write_file_atomic(a.junit, junit_xml(results));
    if (!a.json.empty()) write_file_atomic(a.json, report_json(results));
    const Tally t = tally(results);
    if (t.regressed > 0 || (a.fail_stale && t.stale > 0)) {
        std::fflush(stdout);
        std::exit(1);
    }
}

void run_update(const CheckArgs& a) {
    const std::vector<Golden> cases = read_all(a.files);
    ReferenceCache cache(cache_dir(a.cache, a.no_cache));
    std::vector<Golden> out(cases.size());
    studies::parallel_for(
        cases.size(), [&](std::size_t i) { out[i] = record(record_options(cases[i]), cache, ""); },
        "regress: update", a.jobs);
    for (const Golden& g : out) {
        write_golden(g);
        print_recorded(g);
    }
}

} // namespace

void add_regress_commands(CLI::App& app) {
    CLI::App* reg = app.add_subcommand(
        "regress", "Accuracy regression cases: record a golden case, check golden cases");
    reg->require_subcommand(1);

    auto ra = std::make_shared<RecordArgs>();
    CLI::App* rec = reg->add_subcommand(
        "record", "Run SCENE with a method and step, score it against the reference and store "
                  "the errors with their tolerance bands in a golden file");
    rec->add_option("scene", ra->scene, "Scene file (TOML)")->required();
    rec->add_option("--method", ra->method, "Method name (demlab run --help lists them)")
        ->required();
    rec->add_option("--dt", ra->dt, "Time step, s")->required();
    rec->add_option("--tolerance", ra->tolerance,
                    "Largest band accepted, relative to each figure (caps the derived band)");
    rec->add_option("--abs-tolerance", ra->abs_tolerance,
                    "Largest band accepted, absolute, in each figure's unit (added to "
                    "--tolerance's part)");
    rec->add_option("--rtol", ra->rtol, "Reference relative tolerance (atol = rtol/100)");
    rec->add_option("-o,--output", ra->out,
                    "Golden file to write (default: SCENE-NAME.METHOD.dtDT.json here)");
    rec->add_option("--cache", ra->cache, "Folder caching references between runs");
    rec->add_flag("--no-cache", ra->no_cache, "Solve the reference again, keep nothing");
    rec->callback([ra] {
        if (!(ra->dt > 0)) throw InputError(fmt::format("--dt: expected a step > 0 s"));
        if (ra->tolerance && !(*ra->tolerance >= 0))
            throw InputError("--tolerance: expected a relative tolerance >= 0");
        if (ra->abs_tolerance && !(*ra->abs_tolerance >= 0))
            throw InputError("--abs-tolerance: expected an absolute tolerance >= 0");
        if (!(ra->rtol > 0 && ra->rtol < 1))
            throw InputError("--rtol: expected a relative tolerance in (0, 1)");
        run_record(*ra);
    });

    auto ca = std::make_shared<CheckArgs>();
    CLI::App* chk = reg->add_subcommand(
        "check", "Re-run golden cases; report each as ok, improved, regressed or stale. Exit 0: "
                 "none regressed, 1: some regressed, 2: a bad golden file");
    chk->add_option("files", ca->files, "Golden files")->required();
    CLI::Option* chk_jobs =
        chk->add_option("-j,--jobs", ca->jobs, "Parallel jobs (default: all cores)");
    chk->add_option("--junit", ca->junit, "Write a JUnit XML report to this file");
    chk->add_option("--json", ca->json, "Write a JSON report to this file");
    chk->add_flag("-v,--verbose", ca->verbose, "Show every figure, not only those out of band");
    chk->add_flag("--fail-stale", ca->fail_stale, "Exit 1 when a case is stale too");
    chk->add_option("--cache", ca->cache, "Folder caching references between runs");
    chk->add_flag("--no-cache", ca->no_cache, "Solve every reference again, keep nothing");
    chk->callback([ca, chk_jobs] {
        check_jobs(*chk_jobs, ca->jobs);
        run_check(*ca);
    });

    auto ua = std::make_shared<CheckArgs>();
    CLI::App* upd = reg->add_subcommand(
        "update", "Re-record golden files in place with their own scene, method, step, "
                  "reference and band settings (after an intended change)");
    upd->add_option("files", ua->files, "Golden files")->required();
    CLI::Option* upd_jobs =
        upd->add_option("-j,--jobs", ua->jobs, "Parallel jobs (default: all cores)");
    upd->add_option("--cache", ua->cache, "Folder caching references between runs");
    upd->add_flag("--no-cache", ua->no_cache, "Solve every reference again, keep nothing");
    upd->callback([ua, upd_jobs] {
        check_jobs(*upd_jobs, ua->jobs);
        run_update(*ua);
    });
}

} // namespace demlab::cli
