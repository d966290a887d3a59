// `demlab stability`: the printed tables, stability.csv (+ _limits, _drift)
// and stability.json (studies/stability.hpp).
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "studies/csv_columns.hpp"
#include "studies/stability.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace demlab::studies::stability {
namespace {

// The robustness table's cell of a failed run, by its status string.
std::string letter(const Outcome& o) {
    static const std::map<std::string, std::string> letters = {
        {"blow-up", "BLOW"},    {"newton", "NEWT"},         {"unsupported", "refus"},
        {"non-finite", "NaN!"}, {"no-separation", "stuck"}, {"numerical-error", "NUM"}};
    const auto it = letters.find(stability_status(o));
    return it == letters.end() ? "ok" : it->second;
}

std::string num(double x) {
    if (std::isnan(x)) return "-";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return fmt::format("{:.3g}", x);
}

std::vector<std::string> methods_in(const std::vector<Row>& rows) {
    std::vector<std::string> out;
    for (const Row& r : rows)
        if (r.method != "reference" && std::find(out.begin(), out.end(), r.method) == out.end())
            out.push_back(r.method);
    return out;
}

std::string header(const std::string& first, int width, const std::vector<std::string>& ms) {
    std::string s = fmt::format("  {:<{}}", first, width);
    for (const auto& m : ms)
        s += fmt::format(" {:>7}", m);
    return s + "\n";
}

std::string robustness_text(const std::vector<Row>& rows) {
    const auto ms = methods_in(rows);
    std::string s = "1. a = 2, 3, 5, 9 steps per collision: restitution (single collisions), "
                    "ok (scenes), or the failure\n   (BLOW blow-up reported, NEWT Newton failure, "
                    "refus method refused the scene, stuck still in contact at the end, NaN! "
                    "a non-finite output)\n";
    s += header("case", 34, ms);
    std::map<std::pair<std::string, double>, std::map<std::string, const Row*>> grid;
    std::vector<std::pair<std::string, double>> order;
    int nonfinite = 0, failures = 0;
    for (const Row& r : rows) {
        auto key = std::make_pair(r.case_name, r.a);
        if (!grid.count(key)) order.push_back(key);
        grid[key][r.method] = &r;
        nonfinite += !r.outcome.finite || r.outcome.status == PointStatus::non_finite;
        failures += !r.outcome.ok();
    }
    for (const auto& key : order) {
        s += fmt::format("  {:<34}", fmt::format("{} a={:g}", key.first, key.second));
        for (const auto& m : ms) {
            const Row* r = grid[key][m];
            std::string cell = !r ? "-"
                               : r->outcome.ok() && !std::isnan(r->outcome.restitution)
                                   ? fmt::format("{:.3f}", r->outcome.restitution)
                                   : letter(r->outcome);
            s += fmt::format(" {:>7}", cell);
        }
        s += "\n";
    }
    s += fmt::format("  {} runs, {} failed (each with its message in stability.csv), {} with a "
                     "non-finite output\n",
                     rows.size(), failures, nonfinite);
    std::set<std::string> shown;
    for (const Row& r : rows)
        if (!r.outcome.ok() && shown.insert(stability_status(r.outcome)).second)
            s += fmt::format("  e.g. {} ({}, {}, a={:g}): {}\n", stability_status(r.outcome),
                             r.case_name, r.method, r.a, r.outcome.message);
    return s;
}

std::string limits_text(const std::vector<Limit>& ls) {
    std::vector<std::string> cases, ms;
    std::map<std::pair<std::string, std::string>, const Limit*> grid;
    for (const Limit& l : ls) {
        if (std::find(cases.begin(), cases.end(), l.case_name) == cases.end())
            cases.push_back(l.case_name);
        if (std::find(ms.begin(), ms.end(), l.method) == ms.end()) ms.push_back(l.method);
        grid[{l.case_name, l.method}] = &l;
    }
    std::string s = "2. Largest stable step as the smallest stable a = t_c/dt (inf: unstable at "
                    "every a <= 4096; 0: stable down to a = 1)\n";
    for (std::size_t i = 0; i < cases.size(); ++i)
        s += fmt::format("   [{}] {}\n", i + 1, cases[i]);
    s += fmt::format("  {:<12}", "method");
    for (std::size_t i = 0; i < cases.size(); ++i)
        s += fmt::format(" {:>9}", fmt::format("[{}]", i + 1));
    s += fmt::format(" {:>12} {:>10}\n", "theory w*dt", "theory a");
    for (const auto& m : ms) {
        s += fmt::format("  {:<12}", m);
        double theory = nan;
        for (const auto& c : cases) {
            const Limit* l = grid[{c, m}];
            s += fmt::format(" {:>9}", l ? num(l->a_min) : "-");
            if (l && !std::isnan(l->theory_omega_dt)) theory = l->theory_omega_dt;
        }
        const double ta = std::isnan(theory) ? nan
                          : theory == 0      ? std::numeric_limits<double>::infinity()
                                             : std::numbers::pi / theory;
        s += fmt::format(" {:>12} {:>10}\n", num(theory), num(ta));
    }
    return s;
}

std::string sweeps_text(const std::vector<Row>& rows) {
    const auto ms = methods_in(rows);
    std::string s = "3. Sweeps at a = 50: reference solver's largest relative error of e, x_max, "
                    "t_c against the closed form;\n   per method the larger relative error of "
                    "e and x_max (or the failure)\n";
    std::string section;
    for (const Row& r : rows) {
        if (r.section != section) {
            section = r.section;
            s += fmt::format("  -- {}\n", section);
            s += header(fmt::format("{:<40} {:>9}", "case", "reference"), 50, ms);
        }
        if (r.method != "reference") continue;
        const double ref_err = std::max({std::isnan(r.err_restitution) ? 0 : r.err_restitution,
                                         std::isnan(r.err_max_overlap) ? 0 : r.err_max_overlap,
                                         std::isnan(r.err_duration) ? 0 : r.err_duration});
        s += fmt::format("  {:<40} {:>9}", r.case_name,
                         r.outcome.ok() ? (r.ref_source == "closed form" ? num(ref_err) : "(ref)")
                                        : "FAIL");
        for (const auto& m : ms)
            for (const Row& q : rows)
                if (q.case_name == r.case_name && q.method == m)
                    s += fmt::format(
                        " {:>7}",
                        q.outcome.ok()
                            ? num(std::max(q.err_restitution,
                                           std::isnan(q.err_max_overlap) ? 0.0 : q.err_max_overlap))
                            : letter(q.outcome));
        s += "\n";
    }
    for (const Row& r : rows)
        if (r.method == "reference" && !r.outcome.ok())
            s += fmt::format("  reference failed on {}: {}\n", r.case_name, r.outcome.message);
    return s;
}

std::string drift_text(const std::vector<Drift>& ds) {
    std::string s = "4. Elastic bouncing ball (Hertz, under gravity): energy drift "
                    "(E_end - E_0)/E_0 over N contacts\n";
    s += fmt::format("  {:<12} {:>5} {:>10} {:>10} {:>11} {:>11} {:>8}  {}\n", "method", "a",
                     "asked", "contacts", "drift", "per contact", "wall s", "note");
    for (const Drift& d : ds)
        s += fmt::format("  {:<12} {:>5} {:>10} {:>10} {:>11} {:>11} {:>8}  {}\n", d.method,
                         d.a > 0 ? num(d.a) : "-", d.contacts_asked, d.contacts, num(d.energy_rel),
                         num(d.per_contact), num(d.wall_s),
                         d.outcome.ok() ? d.outcome.message
                                        : stability_status(d.outcome) + ": " + d.outcome.message);
    return s;
}

std::string csv_field(const std::string& s) {
    std::string q = "\"";
    for (char c : s)
        q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
}

std::string g(double x) {
    return fmt::format("{:.17g}", x);
}

// The columns of stability.csv, stability_limits.csv and stability_drift.csv.
const CsvColumns<Row>& row_columns() {
    static const CsvColumns<Row> cols = {
        {"section", [](const Row& r) { return r.section; }},
        {"case", [](const Row& r) { return csv_field(r.case_name); }},
        {"method", [](const Row& r) { return r.method; }},
        {"a", [](const Row& r) { return g(r.a); }},
        {"dt", [](const Row& r) { return g(r.dt); }},
        {"status", [](const Row& r) { return stability_status(r.outcome); }},
        {"restitution", [](const Row& r) { return g(r.outcome.restitution); }},
        {"restitution_ref", [](const Row& r) { return g(r.restitution_ref); }},
        {"err_restitution", [](const Row& r) { return g(r.err_restitution); }},
        {"max_overlap", [](const Row& r) { return g(r.outcome.max_overlap); }},
        {"max_overlap_ref", [](const Row& r) { return g(r.max_overlap_ref); }},
        {"err_max_overlap", [](const Row& r) { return g(r.err_max_overlap); }},
        {"duration", [](const Row& r) { return g(r.outcome.duration); }},
        {"duration_ref", [](const Row& r) { return g(r.duration_ref); }},
        {"err_duration", [](const Row& r) { return g(r.err_duration); }},
        {"ref_source", [](const Row& r) { return csv_field(r.ref_source); }},
        {"finite", [](const Row& r) { return int_field(r.outcome.finite ? 1 : 0); }},
        {"steps", [](const Row& r) { return int_field(r.outcome.steps); }},
        {"wall_s", [](const Row& r) { return g(r.outcome.wall_s); }},
        {"message", [](const Row& r) { return csv_field(r.outcome.message); }},
        {"unstable", [](const Row& r) { return int_field(r.outcome.unstable.empty() ? 0 : 1); }},
    };
    return cols;
}

const CsvColumns<Limit>& limit_columns() {
    static const CsvColumns<Limit> cols = {
        {"case", [](const Limit& l) { return csv_field(l.case_name); }},
        {"method", [](const Limit& l) { return l.method; }},
        {"a_min", [](const Limit& l) { return g(l.a_min); }},
        {"omega_dt", [](const Limit& l) { return g(l.omega_dt); }},
        {"theory_omega_dt", [](const Limit& l) { return g(l.theory_omega_dt); }},
        {"stable_rungs_below", [](const Limit& l) { return int_field(l.unstable_below); }},
        {"failure", [](const Limit& l) { return csv_field(l.failure); }},
        {"wall_s", [](const Limit& l) { return g(l.wall_s); }},
    };
    return cols;
}

const CsvColumns<Drift>& drift_columns() {
    static const CsvColumns<Drift> cols = {
        {"method", [](const Drift& d) { return d.method; }},
        {"a", [](const Drift& d) { return g(d.a); }},
        {"contacts_asked", [](const Drift& d) { return int_field(d.contacts_asked); }},
        {"contacts", [](const Drift& d) { return int_field(d.contacts); }},
        {"energy_rel", [](const Drift& d) { return g(d.energy_rel); }},
        {"per_contact", [](const Drift& d) { return g(d.per_contact); }},
        {"wall_s", [](const Drift& d) { return g(d.wall_s); }},
        {"status", [](const Drift& d) { return stability_status(d.outcome); }},
        {"message", [](const Drift& d) { return csv_field(d.outcome.message); }},
        {"unstable", [](const Drift& d) { return int_field(d.unstable.empty() ? 0 : 1); }},
    };
    return cols;
}

} // namespace

std::string text(const Study& st, const Options&) {
    std::string s;
    std::vector<Row> rob, sw;
    for (const Row& r : st.rows)
        (r.section == "robustness" ? rob : sw).push_back(r);
    if (!rob.empty()) s += robustness_text(rob) + "\n";
    if (!st.limits.empty()) s += limits_text(st.limits) + "\n";
    if (!sw.empty()) s += sweeps_text(sw) + "\n";
    if (!st.drift.empty()) s += drift_text(st.drift);
    return s;
}

void write(const Study& st, const Options& opt) {
    const FolderLock lock(opt.out_dir, "-o", "stability.json"); // one run's files at a time
    const std::filesystem::path dir(opt.out_dir);
    std::string csv = csv_header(row_columns());
    nlohmann::json rows = nlohmann::json::array(), lims = nlohmann::json::array(),
                   drs = nlohmann::json::array();
    auto jn = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
    for (const Row& r : st.rows) {
        const Outcome& o = r.outcome;
        csv += csv_row(row_columns(), r);
        rows.push_back({{"section", r.section},
                        {"case", r.case_name},
                        {"method", r.method},
                        {"a", jn(r.a)},
                        {"dt", jn(r.dt)},
                        {"status", stability_status(o)},
                        {"message", o.message},
                        {"restitution", jn(o.restitution)},
                        {"max_overlap", jn(o.max_overlap)},
                        {"duration", jn(o.duration)},
                        {"restitution_ref", jn(r.restitution_ref)},
                        {"max_overlap_ref", jn(r.max_overlap_ref)},
                        {"duration_ref", jn(r.duration_ref)},
                        {"ref_source", r.ref_source},
                        {"err_restitution", jn(r.err_restitution)},
                        {"err_max_overlap", jn(r.err_max_overlap)},
                        {"err_duration", jn(r.err_duration)},
                        {"finite", o.finite},
                        {"steps", o.steps},
                        {"wall_s", jn(o.wall_s)},
                        {"unstable", !o.unstable.empty()}});
        if (!o.unstable.empty()) rows.back()["unstable_reason"] = o.unstable;
    }
    std::string lcsv = csv_header(limit_columns());
    for (const Limit& l : st.limits) {
        lcsv += csv_row(limit_columns(), l);
        lims.push_back({{"case", l.case_name},
                        {"method", l.method},
                        {"a_min", std::isinf(l.a_min) ? nlohmann::json("inf") : jn(l.a_min)},
                        {"omega_dt", jn(l.omega_dt)},
                        {"theory_omega_dt", std::isinf(l.theory_omega_dt) ? nlohmann::json("inf")
                                                                          : jn(l.theory_omega_dt)},
                        {"stable_rungs_below", l.unstable_below},
                        {"failure_below", l.failure},
                        {"wall_s", l.wall_s}});
    }
    std::string dcsv = csv_header(drift_columns());
    for (const Drift& d : st.drift) {
        dcsv += csv_row(drift_columns(), d);
        drs.push_back({{"method", d.method},
                       {"a", jn(d.a)},
                       {"contacts_asked", d.contacts_asked},
                       {"contacts", d.contacts},
                       {"energy_rel", jn(d.energy_rel)},
                       {"per_contact", jn(d.per_contact)},
                       {"wall_s", d.wall_s},
                       {"status", stability_status(d.outcome)},
                       {"message", d.outcome.message},
                       {"unstable", !d.unstable.empty()}});
    }
    nlohmann::json j = {{"criterion",
                         {{"energy_tol", opt.limits.energy_tol},
                          {"a_range", {opt.limits.a_lo, opt.limits.a_hi}},
                          {"bisections", opt.limits.bisections}}},
                        {"sweep_a", opt.sweep_a},
                        {"rows", rows},
                        {"limits", lims},
                        {"drift", drs}};
    write_file_atomic((dir / "stability.csv").string(), csv);
    write_file_atomic((dir / "stability_limits.csv").string(), lcsv);
    write_file_atomic((dir / "stability_drift.csv").string(), dcsv);
    write_file_atomic((dir / "stability.json").string(), j.dump(2) + "\n");
    write_file_atomic((dir / "stability.txt").string(), text(st, opt));
}

Study run(const Options& opt) {
    Study s;
    if (opt.run_robustness) s.rows = robustness(opt);
    if (opt.run_limits) s.limits = limits(opt);
    if (opt.run_sweeps) {
        auto sw = sweeps(opt);
        s.rows.insert(s.rows.end(), sw.begin(), sw.end());
    }
    if (opt.run_drift) s.drift = drift(opt);
    return s;
}

} // namespace demlab::studies::stability
