// `demlab study ...`: the published accuracy studies as commands.
//   study danby --sweep dt|nfm|alpha|restitution [-o DIR] [--methods LIST]
//               [--points N] [--quick] [--write-golden FILE] [--check-golden FILE]
//   study zhang-whiten [-o DIR]      (added by the table-method work, below)
//   study chung-ooi [-o DIR] [--tests LIST] [--points N] [--rtol R] [--no-plot]
//                   [--engine LIST] [--steps-per-contact LIST]
#include "cli/commands.hpp"
#include "cli/option_checks.hpp"
#include "common/budget.hpp"
#include "common/errors.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/scene.hpp"
#include "dem/granular.hpp"
#include "studies/chung_ooi.hpp"
#include "studies/danby_golden.hpp"
#include "studies/danby_output.hpp"
#include "studies/danby_sweeps.hpp"
#include "studies/sweep.hpp"
#include "studies/zhang_whiten.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace demlab::cli {
namespace {

struct DanbyArgs {
    std::string sweep;
    std::string out;
    std::vector<std::string> methods;
    int points = 0; // 0: not given (the sweep's default)
    bool points_given = false;
    bool quick = false;
    unsigned threads = 0;
    int free_steps = studies::danby::default_free_steps;
    std::vector<double> nfms;
    double beta = 0.5;
    std::string startup = "rk4";
    std::string restart = "never";
    double newton_tol = 1e-12;
    int newton_max_iter = 20;
    double rtol = reference::Options{}.rtol;
    std::string write_golden;
    std::string check_golden;
};

studies::danby::SweepOptions sweep_options(const DanbyArgs& a) {
    studies::danby::SweepOptions o;
    if (!a.sweep.empty()) o.sweep = studies::danby::parse_sweep(a.sweep);
    o.methods = a.methods;
    o.points = a.points;
    o.quick = a.quick;
    o.threads = studies::checked_threads(a.threads, "--threads");
    if (a.free_steps < 1 || a.free_steps > max_free_steps)
        throw InputError(fmt::format("--free-steps: expected a whole number from 1 to {} (a point "
                                     "runs ~3x as many steps), got {}",
                                     max_free_steps, a.free_steps));
    if (a.points < 0 || (a.points == 0 && a.points_given))
        throw InputError(fmt::format("--points: expected a number >= 1 (leave it out for the "
                                     "sweep's default), got {}",
                                     a.points));
    o.free_steps = a.free_steps;
    for (double n : a.nfms)
        if (!(std::abs(n) <= 0.5))
            throw InputError(fmt::format("--nfm: expected values in [-0.5, 0.5], got {}", n));
    o.nfms = a.nfms;
    if (!(a.beta >= 0))
        throw InputError(fmt::format("--beta: expected a number >= 0, got {}", a.beta));
    o.beta = a.beta;
    if (a.startup == "rk4")
        o.engine.startup = dem::Startup::rk4;
    else if (a.startup == "low-order")
        o.engine.startup = dem::Startup::low_order;
    else
        throw InputError(
            fmt::format("--startup: expected rk4 or low-order, got \"{}\"", a.startup));
    if (a.restart == "never")
        o.engine.restart = dem::Restart::never;
    else if (a.restart == "contact-change")
        o.engine.restart = dem::Restart::contact_change;
    else
        throw InputError(
            fmt::format("--restart: expected never or contact-change, got \"{}\"", a.restart));
    if (!(a.newton_tol > 0 && a.newton_tol < 1))
        throw InputError(
            fmt::format("--newton-tol: expected a number in (0, 1), got {}", a.newton_tol));
    if (a.newton_max_iter < 1)
        throw InputError(
            fmt::format("--newton-max-iter: expected at least 1, got {}", a.newton_max_iter));
    if (!(a.rtol > 0 && a.rtol < 1))
        throw InputError(fmt::format("--rtol: expected a number in (0, 1), got {}", a.rtol));
    o.engine.newton_tol = a.newton_tol;
    o.engine.newton_max_iter = a.newton_max_iter;
    o.reference.rtol = a.rtol;
    return o;
}

void run_danby(const DanbyArgs& a) {
    namespace d = studies::danby;
    if (a.sweep.empty() && a.write_golden.empty() && a.check_golden.empty())
        throw InputError("study danby: give --sweep dt|nfm|alpha|restitution, --write-golden "
                         "FILE or --check-golden FILE");
    const d::SweepOptions o = sweep_options(a);
    if (!a.write_golden.empty() || !a.check_golden.empty()) {
        const d::SweepResult g = d::run_golden(o);
        if (!a.write_golden.empty()) {
            write_file_atomic(a.write_golden, d::golden_json(g, {}).dump(2) + "\n");
            fmt::print("wrote {} ({} points at a = {})\n", a.write_golden, g.points.size(),
                       d::golden_resolution);
        }
        if (!a.check_golden.empty()) {
            const auto bad = d::check_golden(d::read_golden(a.check_golden), g);
            for (const auto& m : bad)
                fmt::print("outside the band: {}\n", m);
            fmt::print("{}: {} of {} points within the golden band\n", a.check_golden,
                       g.points.size() - std::min(bad.size(), g.points.size()), g.points.size());
            if (!bad.empty())
                throw NumericalError(NumericalKind::golden_band,
                                     fmt::format("{}: {} value(s) outside the golden band",
                                                 a.check_golden, bad.size()));
        }
        if (a.sweep.empty()) return;
    }
    const d::SweepResult r = d::run_sweep(o);
    const std::string dir = a.out.empty() ? "out/study-danby-" + a.sweep : a.out;
    const auto drawn = d::write_outputs(r, dir);
    fmt::print("{}", d::summary_text(r));
    int not_drawn = 0;
    for (const auto& m : drawn)
        if (m.rfind("wrote ", 0) != 0) {
            if (not_drawn++ == 0) fmt::print("{}\n", m);
        }
    fmt::print("wrote {}/points.csv, {}/fits.json and {} figure(s){}\n", dir, dir, drawn.size(),
               not_drawn ? fmt::format(" ({} not drawn, see above)", not_drawn) : "");
}

void add_danby(CLI::App& study) {
    auto args = std::make_shared<DanbyArgs>();
    CLI::App* c = study.add_subcommand(
        "danby", "Danby, Shrimpton & Palmer (2013): error of every scheme through one Hertz "
                 "collision, against dt, N_FM, alpha or restitution");
    c->add_option("--sweep", args->sweep, "dt | nfm | alpha | restitution");
    c->add_option("-o,--output", args->out, "output folder (default out/study-danby-<sweep>)");
    c->add_option("--methods", args->methods, "schemes, comma-separated (default: every classic)")
        ->delimiter(',');
    CLI::Option* points =
        c->add_option("--points", args->points, "points along the swept axis (default per sweep)");
    c->add_flag("--quick", args->quick, "a coarse sweep (for tests)");
    c->add_option("--threads", args->threads, "threads (default: all cores)");
    c->add_option("--free-steps", args->free_steps, "time points before the impact (default 10)");
    c->add_option("--nfm", args->nfms,
                  "N_FM values, comma-separated (dt, alpha, restitution sweeps; default 0,0.5)")
        ->delimiter(',');
    c->add_option("--beta", args->beta,
                  "damped cases: exponent of x in the damping term (default 0.5: Kuwabara-Kono; "
                  "other values use the general law)");
    c->add_option("--startup", args->startup, "multistep start-up: rk4 (default) | low-order");
    c->add_option("--restart", args->restart,
                  "multistep history: never (default) | contact-change");
    c->add_option("--newton-tol", args->newton_tol, "implicit schemes: Newton tolerance");
    c->add_option("--newton-max-iter", args->newton_max_iter, "implicit schemes: Newton cap");
    c->add_option("--rtol", args->rtol, "reference solver relative tolerance (damped cases)");
    c->add_option("--write-golden", args->write_golden,
                  "write the a = 50 accuracy-regression file (data/golden/danby_a50.json)");
    c->add_option("--check-golden", args->check_golden,
                  "compare the a = 50 errors with a golden file (exit 3 when outside the band)");
    c->callback([args, points] {
        args->points_given = points->count() > 0;
        run_danby(*args);
    });
}

void add_zhang_whiten(CLI::App& study) {
    auto o = std::make_shared<studies::zw::Options>();
    CLI::App* c = study.add_subcommand(
        "zhang-whiten", "Zhang & Whiten (1998), examples 1 and 2: the table method against force "
                        "summation and every classic scheme, scored against the reference");
    c->add_option("-o,--output", o->out_dir, "output folder (default out/study-zhang-whiten)");
    c->add_option("--example", o->examples, "examples to run, comma-separated (default 1,2)")
        ->delimiter(',')
        ->check(CLI::IsMember({1, 2}));
    c->add_option("--scenes", o->scenes_dir,
                  "folder holding zhang_whiten_1.toml and zhang_whiten_2.toml (default "
                  "data/scenes)");
    c->add_option("--table-cache", o->table_cache, "table cache folder (default build/tables)");
    c->add_option("--accuracy", o->accuracy, "motion tables' requested accuracy (default 1e-5)")
        ->check(in_range(1e-9, 0.1));
    c->add_option("--repeats", o->repeats, "wall-time repeats per run (median; default 3)")
        ->check(in_range(1, 100));
    c->add_flag("!--no-classic", o->classic,
                "only the paper's runs (table, table-curve, force summation)");
    c->add_flag("!--no-plot", o->plot, "write the data, draw no figure");
    c->callback([o] {
        const studies::zw::StudyResult r = studies::zw::run_study(*o);
        fmt::print("{}", studies::zw::summary_text(r));
        if (!r.plot_message.empty()) fmt::print("{}\n", r.plot_message);
        fmt::print("wrote {0}/runs.csv, {0}/series.csv, {0}/zhang-whiten.json and the figures\n",
                   o->out_dir);
    });
}

void add_chung_ooi(CLI::App& study) {
    auto o = std::make_shared<studies::chung_ooi::Options>();
    CLI::App* c = study.add_subcommand(
        "chung-ooi", "Chung & Ooi (2011): the eight single-impact benchmark tests (normal and "
                     "oblique, with friction and spin) by the frictional reference against the "
                     "closed forms");
    c->add_option("-o,--output", o->out_dir, "output folder (default out/study-chung-ooi)");
    c->add_option("--tests", o->tests, "tests to run, comma-separated (default 1,2,...,8)")
        ->delimiter(',');
    c->add_option("--points", o->points, "points per curve (default per test)");
    c->add_option("--rtol", o->rtol, "reference relative tolerance (default 1e-13)");
    c->add_flag("!--no-plot", o->plot, "write the data, draw no figure");
    c->add_option(
         "--engine", o->engine_methods,
         "fixed-step schemes to run on every point beside the reference, "
         "comma-separated (verlet, se and the explicit generic schemes: rk2, rk4, ab2, ab4, "
         "abm4, gear; not bd*)")
        ->delimiter(',');
    c->add_option("--steps-per-contact", o->engine_steps,
                  "with --engine: dt = each point's contact duration / N, comma-separated "
                  "(default 50)")
        ->delimiter(',');
    c->callback([o] {
        Scene frictional; // what the oblique tests are, for the scheme check
        frictional.source = "chung-ooi's oblique tests";
        frictional.rules.emplace_back().friction.mu = 0.1;
        for (const std::string& m : o->engine_methods) {
            std::string why = dem::many_body_refusal(m);
            if (why.empty()) why = dem::friction_refusal(frictional, m);
            if (!why.empty()) throw InputError("--engine: " + why);
        }
        for (int n : o->engine_steps)
            if (n < 4 || n > 100000)
                throw InputError(fmt::format(
                    "--steps-per-contact: expected a whole number from 4 to 100000, got {}", n));
        for (int t : o->tests)
            if (t < 1 || t > 8)
                throw InputError(
                    fmt::format("--tests: expected test numbers from 1 to 8, got {}", t));
        if (o->points < 0 || o->points > 1000)
            throw InputError(fmt::format("--points: expected a whole number from 1 to 1000 "
                                         "(leave it out for each test's default), got {}",
                                         o->points));
        if (!(o->rtol >= 1e-14 && o->rtol <= 1e-6))
            throw InputError(
                fmt::format("--rtol: expected a number from 1e-14 to 1e-6, got {}", o->rtol));
        check_output_folder(o->out_dir, "-o");
        studies::chung_ooi::StudyResult r = studies::chung_ooi::run_study(*o);
        fmt::print("{}", studies::chung_ooi::summary_text(r));
        if (!r.plot_message.empty()) fmt::print("{}\n", r.plot_message);
        fmt::print("wrote {0}/test-N.csv, {0}/chung-ooi.json and the figures\n", o->out_dir);
        if (!r.pass())
            throw NumericalError(NumericalKind::inaccuracy,
                                 "chung-ooi: the reference missed a closed form or its own "
                                 "convergence check (see chung-ooi.json)");
    });
}

} // namespace

void add_study_commands(CLI::App& app) {
    CLI::App* study = app.add_subcommand("study", "the published accuracy studies as commands");
    study->require_subcommand(1);
    add_danby(*study);

    add_zhang_whiten(*study);
    add_chung_ooi(*study);
}

} // namespace demlab::cli
