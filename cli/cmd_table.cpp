// `demlab table build ...` and `demlab table show FILE`: the tables of the
// Zhang & Whiten method (docs/table-method.md).
//   demlab table build --law tsuji --k 2000 --a 0.4 --mass 40 --dt 0.01 -o FILE
//   demlab table build --scene S.toml --contact A-B --dt 0.01 -o FILE
//   demlab table build --law tsuji --k 2000 --a 0.4 --mass 40 --curve -o FILE
#include "cli/commands.hpp"
#include "common/closed_forms.hpp"
#include "common/errors.hpp"
#include "common/law_registry.hpp"
#include "common/table_file.hpp"
#include "reference/table_builder.hpp"
#include "reference/table_cache.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>

namespace demlab::cli {
namespace {

struct BuildArgs {
    std::string law, scene, contact, out, end = "overlap";
    std::map<std::string, std::optional<double>> params{{"k", {}},     {"c", {}},    {"a", {}},
                                                        {"alpha", {}}, {"beta", {}}, {"gamma", {}}};
    double mass = 0, dt = 0, v_max = 0, accuracy = 1e-5, grid_dx = 0, grid_dv = 0;
    int lambda_nodes = reference::default_lambda_nodes;
    bool curve = false;
};

struct Resolved {
    Law law;
    double m_eff;
    double v_max;
};

Resolved from_flags(const BuildArgs& a) {
    const LawInfo* info = find_law(a.law);
    if (!info)
        throw InputError(fmt::format("--law: unknown law \"{}\" (valid: {})", a.law, law_names()));
    if (a.end != "overlap" && a.end != "force")
        throw InputError(fmt::format("--end: expected overlap or force, got \"{}\"", a.end));
    std::map<std::string, double> p;
    for (const ParamSpec& s : info->params) {
        const auto& given = a.params.at(std::string(s.name));
        if (!given && !s.default_value)
            throw InputError(fmt::format("--{}: law {} needs it ({}, {})", s.name, a.law,
                                         s.description, s.unit));
        const double v = given ? *given : *s.default_value;
        if (!std::isfinite(v) || (s.positive ? !(v > 0) : !(v >= 0)))
            throw InputError(
                fmt::format("--{} = {}: expected {} 0", s.name, v, s.positive ? ">" : ">="));
        p[std::string(s.name)] = v;
    }
    for (const auto& [name, v] : a.params) {
        if (!v) continue;
        bool known = false;
        for (const ParamSpec& s : info->params)
            known = known || s.name == name;
        if (!known)
            throw InputError(fmt::format("--{}: law {} has no parameter {}", name, a.law, name));
    }
    if (!(a.mass > 0) || !std::isfinite(a.mass))
        throw InputError(fmt::format("--mass = {}: expected the effective mass > 0 kg", a.mass));
    const Law law = info->make(p, a.end == "force" ? EndRule::force : EndRule::overlap);
    if (!a.curve && !(a.v_max > 0))
        throw InputError("--vmax: the largest overlap rate the table covers (m/s) is needed "
                         "when the table is not built from a scene");
    if (a.curve && !(a.v_max > 0) && !table::normalise_family(law, a.mass).speed_free())
        throw InputError(fmt::format(
            "--vmax: law {}'s normalised damping depends on the impact speed, so its curve is "
            "a family over the impact speeds up to --vmax (m/s), which is needed",
            a.law));
    return {law, a.mass, a.v_max};
}

Resolved from_scene(const BuildArgs& a) {
    const Scene scene = read_scene(a.scene);
    std::string names;
    for (const Contact& c : scene.contacts) {
        const std::string name =
            fmt::format("{}-{}", scene.bodies[static_cast<std::size_t>(c.a)].id, scene.id_b(c));
        names += (names.empty() ? "" : ", ") + name;
        if (name == a.contact || (a.contact.empty() && scene.contacts.size() == 1))
            return {c.law, c.m_eff, a.v_max > 0 ? a.v_max : reference::speed_bound(scene, c)};
    }
    throw InputError(fmt::format("--contact: {} has no contact \"{}\" (its contacts: {})", a.scene,
                                 a.contact, names));
}

void check_numbers(const BuildArgs& a) {
    if (!(a.accuracy > 0 && a.accuracy < 1))
        throw InputError(
            fmt::format("--accuracy: expected a relative error in (0, 1), got {}", a.accuracy));
    for (const auto& [flag, v] : {std::pair{"--grid-dx", a.grid_dx},
                                  {"--grid-dv", a.grid_dv},
                                  {"--vmax", a.v_max},
                                  {"--dt", a.dt}})
        if (!(v >= 0 && std::isfinite(v)))
            throw InputError(fmt::format("{}: expected a number > 0, got {}", flag, v));
}

// The contact's scales at the rate the table covers (closed forms of the
// undamped law: damping changes neither by orders). The builder integrates
// in double precision and forms powers and products of up to three of
// them (x^alpha, v^2 m, tolerances x rtol): each within 1e-100 ... 1e100
// keeps those finite and normal. The step must lie within 1e-6 ... 1 of the
// contact duration: below, an entry's change dx ~ a dt^2 is rounding next
// to the overlap; above, the contact ends inside a step (the finer check of
// build_motion_table names the overlap). A fixed grid spacing above 1e3 x
// the range it spans leaves no node inside the contact.
void check_scales(const BuildArgs& a, const Resolved& r) {
    std::string src = a.scene.empty() ? "--law " + std::string(law_name(r.law))
                                      : fmt::format("--scene {} --contact {}", a.scene, a.contact);
    for (const auto& [name, v] : a.params)
        if (v) src += fmt::format(" --{} {:g}", name, *v);
    if (a.scene.empty()) src += fmt::format(" --mass {:g}", r.m_eff);
    src += fmt::format(" --vmax {:g}", r.v_max);
    const double x = closed_form::estimated_max_overlap(r.law, r.m_eff, r.v_max);
    const double tc = std::visit(
        [&](const auto& l) {
            using L = std::decay_t<decltype(l)>;
            if constexpr (std::is_same_v<L, Linear>)
                return closed_form::linear_duration(r.m_eff, l.k, 0.0, EndRule::overlap);
            else
                return closed_form::estimated_collision_time(r.law, r.m_eff, r.v_max);
        },
        r.law);
    const struct {
        const char* what;
        double value;
        const char* unit;
    } scales[] = {{"maximum overlap at --vmax", x, "m"},
                  {"contact duration at --vmax", tc, "s"},
                  {"rate --vmax", r.v_max, "m/s"},
                  {"peak acceleration (--vmax / duration)", r.v_max / tc, "m/s^2"}};
    for (const auto& q : scales)
        if (!(q.value >= 1e-100 && q.value <= 1e100))
            throw InputError(fmt::format(
                "{}: the contact's {} is {:.3g} {}, expected within 1e-100 ... 1e+100 {} (the "
                "range the table builder integrates in double precision); change the flags "
                "that set it",
                src, q.what, q.value, q.unit, q.unit));
    if (!a.curve && a.dt > 0 && !(a.dt >= 1e-6 * tc && a.dt <= tc))
        throw InputError(fmt::format(
            "--dt = {:g}: expected a table step within 1e-6 ... 1 x the contact duration {:.3g} s "
            "({:.3g} ... {:.3g} s) for {}",
            a.dt, tc, 1e-6 * tc, tc, src));
    for (const auto& [flag, v, span, unit] :
         {std::tuple{"--grid-dx", a.grid_dx, x, "m"}, {"--grid-dv", a.grid_dv, r.v_max, "m/s"}})
        if (v > 1e3 * span)
            throw InputError(fmt::format("{} = {:g}: expected a spacing of at most 1e3 x the "
                                         "range it spans, {:.3g} {} (for {})",
                                         flag, v, 1e3 * span, unit, src));
}

void build(const BuildArgs& a) {
    if (a.out.empty()) throw InputError("-o: the table file to write is needed");
    check_numbers(a);
    const Resolved r = a.scene.empty() ? from_flags(a) : from_scene(a);
    if (!a.curve) check_scales(a, r); // every flag checked before any CVODE call
    if (a.curve && !table::normalise_family(r.law, r.m_eff).speed_free()) {
        const table::CurveFamily f =
            reference::build_curve_family(r.law, r.m_eff, r.v_max, a.lambda_nodes);
        table::write_curve(a.out, f.curves.back(), &f);
        double seconds = 0;
        for (const table::Curve& c : f.curves)
            seconds += c.build_seconds;
        fmt::print("{}: family of {} normalised curves of {} (impact speeds up to {} m/s, "
                   "lambda 0 ... {:.6g}; restitution {:.12g} at {} m/s, built in {:.3f} s)\n",
                   a.out, f.curves.size(), law_name(r.law), f.v_max, f.lambda_max(),
                   f.curves.back().restitution(), f.v_max, seconds);
        return;
    }
    if (a.curve) {
        const table::Curve c = reference::build_curve(r.law, r.m_eff);
        table::write_curve(a.out, c);
        fmt::print("{}: normalised curve of {} ({} samples, restitution {:.12g}, measured "
                   "interpolation error {:.2e}, built in {:.3f} s)\n",
                   a.out, law_name(r.law), c.t.size(), c.restitution(), c.interp_error,
                   c.build_seconds);
        return;
    }
    if (!(a.dt > 0)) throw InputError("--dt: the table step (s) is needed, > 0");
    reference::MotionSpec spec{r.law, r.m_eff, a.dt, r.v_max};
    spec.accuracy = a.accuracy;
    spec.grid_dx = a.grid_dx;
    spec.grid_dv = a.grid_dv;
    spec.lambda_nodes = a.lambda_nodes;
    const table::MotionTable t = reference::build_motion_table(spec);
    table::write_motion_table(a.out, t);
    fmt::print("{}: motion table of {} (m_eff {} kg, step {} s, |v| <= {} m/s, x <= {} m): "
               "contact grid {} x {}, onset grid {} x {}; measured accuracy {:.2e} (asked "
               "{:.2e}; errors dv {:.2e} m/s, dx {:.2e} m); built in {:.2f} s ({} "
               "integrations)\n",
               a.out, law_name(r.law), r.m_eff, a.dt, t.v_max, t.x_max, t.contact.x.n,
               t.contact.v.n, t.onset.x.n, t.onset.v.n, t.accuracy(), t.requested_accuracy,
               t.err_dv, t.err_dx, t.build_seconds, t.integrations);
    if (t.accuracy() > a.accuracy)
        fmt::print(stderr,
                   "demlab: warning: the accuracy asked for ({:.2e}) was not reached within the "
                   "node cap; the table states what it reached\n",
                   a.accuracy);
}

} // namespace

void add_table_commands(CLI::App& app) {
    CLI::App* table = app.add_subcommand("table", "build and inspect Zhang & Whiten tables");
    table->require_subcommand(1);

    auto args = std::make_shared<BuildArgs>();
    CLI::App* b = table->add_subcommand("build", "build a motion table (or --curve) and write it");
    b->add_option("--law", args->law, "contact law: " + law_names());
    for (auto& [name, v] : args->params)
        b->add_option("--" + name, v, "law parameter " + name);
    b->add_option("--end", args->end, "end of contact: overlap (default) or force");
    b->add_option("--mass", args->mass, "effective mass of the pair, kg");
    b->add_option("--scene", args->scene, "take law and mass from this scene's contact");
    b->add_option("--contact", args->contact, "the scene contact, as A-B (ids)");
    b->add_option("--dt", args->dt, "table step, s");
    b->add_option("--vmax", args->v_max, "largest overlap rate covered, m/s (scene: bound)");
    b->add_option("--accuracy", args->accuracy,
                  "max interpolation error / max entry, for dv and dx (default 1e-5)");
    b->add_option("--grid-dx", args->grid_dx, "fixed overlap spacing instead (paper: 0.05)");
    b->add_option("--grid-dv", args->grid_dv, "fixed rate spacing instead (paper: 1)");
    b->add_flag("--curve", args->curve, "write the normalised curve only (table-curve)");
    b->add_option("--lambda-nodes", args->lambda_nodes,
                  "speed-dependent laws (kuwabara-kono): curves in the family over lambda "
                  "(default " +
                      std::to_string(reference::default_lambda_nodes) + ")");
    b->add_option("-o,--output", args->out, "table file to write")->required();
    b->callback([args] {
        if (args->law.empty() == args->scene.empty())
            throw InputError("table build: give either --law (with its parameters and --mass) "
                             "or --scene (with --contact)");
        build(*args);
    });

    auto file = std::make_shared<std::string>();
    CLI::App* s = table->add_subcommand("show", "print a table file's header (checked fully)");
    s->add_option("file", *file, "table file")->required();
    s->callback([file] { fmt::print("{}\n", table::describe(*file)); });
}

} // namespace demlab::cli
