// Outputs of `demlab study chung-ooi`: test-N.csv (every point of the
// test's curves), engines.csv (engine points against the reference, when
// given), chung-ooi.json (per test and material: the check, its tolerance,
// the largest error, pass/fail; the assumptions) and the paper's figures
// through common/plot.
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/plot.hpp"
#include "studies/chung_ooi.hpp"
#include "studies/csv_columns.hpp"

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

namespace demlab::studies::chung_ooi {

namespace {

using json = nlohmann::json;

std::string num(double x) {
    return std::isfinite(x) ? fmt::format("{:.12g}", x) : "";
}

const std::vector<std::string> assumptions = {
    "test values as reproduced by the public Yade (tests 1-4) and PySPH (tests 5-8) scripts of "
    "the paper's benchmarks; the paper's own table was not available",
    "rigid plane: E* = E/(1 - nu^2), G* = G/(2 - nu); Hertz k = 4/3 E* sqrt(R*), Mindlin kt(x) = "
    "8 G* sqrt(R* x), no tangential damping, lever arms = radii",
    "e < 1: Tsuji law, contact ended when the force returns to 0 (no attraction), damping set "
    "for e by bisection on the reference",
    "test 5: R = 10 mm, vn = 5 m/s, mu = 0.3, e = 1",
    "test 7: both spheres spin with the same omega",
    "test 8: a 0.1 m sphere with spin onto a resting 0.5 m sphere of the same material",
    "Thornton, Cummins & Cleary (2011, 2013) cases not included: their definitions were not "
    "found; their normalised plot is test 5's",
};

struct R {
    const Curve& c;
    const Row& r;
};
const CsvColumns<R>& columns() {
    static const CsvColumns<R> cols = {
        {"test", [](const R& x) { return int_field(x.c.c.test); }},
        {"material", [](const R& x) { return x.c.c.material.name; }},
        {"x", [](const R& x) { return num(x.r.x); }},
        {"check", [](const R& x) { return x.r.check; }},
        {"status", [](const R& x) { return std::string(x.r.pass ? "pass" : "fail"); }},
        {"error", [](const R& x) { return num(x.r.error); }},
        {"tolerance", [](const R& x) { return num(x.r.tolerance); }},
        {"en", [](const R& x) { return num(x.r.q.en); }},
        {"et", [](const R& x) { return num(x.r.q.et); }},
        {"spin", [](const R& x) { return num(x.r.q.spin); }},
        {"vt", [](const R& x) { return num(x.r.q.vt); }},
        {"psi1", [](const R& x) { return num(x.r.q.psi1); }},
        {"psi2", [](const R& x) { return num(x.r.q.psi2); }},
        {"rebound_angle_deg", [](const R& x) { return num(x.r.q.angle); }},
        {"spin_normalised", [](const R& x) { return num(x.r.q.spin_n); }},
        {"cf_en", [](const R& x) { return num(x.r.closed.en); }},
        {"cf_et", [](const R& x) { return num(x.r.closed.et); }},
        {"cf_spin", [](const R& x) { return num(x.r.closed.spin); }},
        {"cf_vt", [](const R& x) { return num(x.r.closed.vt); }},
        {"cf_psi2", [](const R& x) { return num(x.r.closed.psi2); }},
        {"cf_rebound_angle_deg", [](const R& x) { return num(x.r.closed.angle); }},
        {"cf_spin_normalised", [](const R& x) { return num(x.r.closed.spin_n); }},
        {"max_overlap", [](const R& x) { return num(x.r.xmax); }},
        {"cf_max_overlap", [](const R& x) { return num(x.r.xmax_cf); }},
        {"duration", [](const R& x) { return num(x.r.tc); }},
        {"cf_duration", [](const R& x) { return num(x.r.tc_cf); }},
        {"max_force", [](const R& x) { return num(x.r.fmax); }},
        {"cf_max_force", [](const R& x) { return num(x.r.fmax_cf); }},
        {"normal_rotation_rad", [](const R& x) { return num(x.r.ref.rotation); }},
        {"steps", [](const R& x) { return int_field(x.r.ref.steps); }},
        {"events", [](const R& x) { return x.r.events; }},
    };
    return cols;
}

plot::Figure figure(int test, const std::string& what, const std::string& ylabel,
                    const std::string& xlabel) {
    plot::Figure f;
    f.title = fmt::format("Chung & Ooi test {}: {}", test, what);
    f.xlabel = xlabel;
    f.ylabel = ylabel;
    return f;
}

// Reference (lines) and closed form (points) of `get` for every curve of a test.
template <class Get>
void add_curves(plot::Figure& f, const std::vector<const Curve*>& cs, Get get,
                const std::vector<EngineCurve>& engines) {
    for (const Curve* c : cs) {
        plot::Series ref{c->c.material.name + " reference", {}, {}, "lines", true};
        plot::Series cf{c->c.material.name + " rigid-body closed form", {}, {}, "points"};
        for (const Row& r : c->rows) {
            ref.x.push_back(r.x);
            ref.y.push_back(get(r.q));
            cf.x.push_back(r.x);
            cf.y.push_back(get(r.closed));
        }
        f.series.push_back(ref);
        f.series.push_back(cf);
        for (const EngineCurve& e : engines) {
            if (e.test != c->c.test || e.material != c->c.material.name) continue;
            plot::Series s{c->c.material.name + " " + e.label, {}, {}, "points"};
            for (std::size_t i = 0; i < e.after.size() && i < c->c.points.size(); ++i) {
                s.x.push_back(c->c.points[i].x);
                s.y.push_back(get(quantities(c->c.points[i], c->rows[i].ref, e.after[i])));
            }
            f.series.push_back(s);
        }
    }
}

std::vector<std::pair<plot::Figure, std::string>> figures(const StudyResult& r) {
    std::map<int, std::vector<const Curve*>> by;
    for (const Curve& c : r.curves)
        by[c.c.test].push_back(&c);
    std::vector<std::pair<plot::Figure, std::string>> out;
    for (const auto& [t, cs] : by) {
        const std::string xl = cs.front()->c.xlabel, p = fmt::format("test-{}-", t);
        if (t <= 2) {
            plot::Figure f =
                figure(t, "normal force against overlap", "normal force (N)", "overlap (m)");
            for (const Curve* c : cs) {
                const Point& pt = c->c.points.front();
                ob::Options o;
                o.series = true;
                const ob::Result res = ob::solve(pt.problem, o);
                const double k = std::visit([](const auto& l) { return l.k; }, pt.problem.law);
                plot::Series s{c->c.material.name + " reference", {}, {}, "lines", true};
                plot::Series h{c->c.material.name + " Hertz k x^1.5", {}, {}, "points"};
                for (const ob::Sample& q : res.series) {
                    s.x.push_back(q.x);
                    s.y.push_back(q.Fn);
                    h.x.push_back(q.x);
                    h.y.push_back(k * std::pow(std::max(q.x, 0.0), 1.5));
                }
                f.series.push_back(s);
                f.series.push_back(h);
            }
            out.push_back({f, p + "force.png"});
            continue;
        }
        if (t == 3) {
            plot::Figure f =
                figure(t, "output against input restitution", "normal restitution", xl);
            add_curves(
                f, cs, [](const Quantities& q) { return q.en; }, r.engines);
            out.push_back({f, p + "restitution.png"});
            continue;
        }
        if (t == 5) {
            plot::Figure a = figure(t, "normalised rebound slip", "psi2 = 2 vt'/(mu (1+e) vn)", xl);
            add_curves(
                a, cs, [](const Quantities& q) { return q.psi2; }, r.engines);
            out.push_back({a, p + "psi.png"});
            plot::Figure b = figure(t, "normalised rebound spin", "R w'/(mu vn)", xl);
            add_curves(
                b, cs, [](const Quantities& q) { return q.spin_n; }, r.engines);
            out.push_back({b, p + "spin.png"});
            continue;
        }
        plot::Figure a =
            figure(t, "rebound angle of the contact point", "atan(vt'/vn') (degrees)", xl);
        add_curves(
            a, cs, [](const Quantities& q) { return q.angle; }, r.engines);
        out.push_back({a, p + "rebound-angle.png"});
        plot::Figure b = figure(t, "rebound spin", "spin after (rad/s)", xl);
        add_curves(
            b, cs, [](const Quantities& q) { return q.spin; }, r.engines);
        out.push_back({b, p + "spin.png"});
        if (t == 4) {
            plot::Figure c = figure(t, "tangential restitution", "u'/u", xl);
            add_curves(
                c, cs, [](const Quantities& q) { return q.et; }, r.engines);
            out.push_back({c, p + "tangential-restitution.png"});
        } else {
            plot::Figure c = figure(t, "rebound slip of the contact point", "vt' (m/s)", xl);
            add_curves(
                c, cs, [](const Quantities& q) { return q.vt; }, r.engines);
            out.push_back({c, p + "slip.png"});
        }
    }
    return out;
}

json curve_json(const Curve& c) {
    std::map<std::string, json> checks;
    double worst = 0;
    for (const Row& r : c.rows) {
        json& k = checks[r.check];
        if (k.is_null()) k = {{"points", 0}, {"failed", 0}, {"max_error", 0.0}, {"tolerance", 0.0}};
        k["points"] = k["points"].get<int>() + 1;
        k["failed"] = k["failed"].get<int>() + (r.pass ? 0 : 1);
        k["max_error"] = std::max(k["max_error"].get<double>(), r.error);
        k["tolerance"] = std::max(k["tolerance"].get<double>(), r.tolerance);
        worst = std::max(worst, r.error / r.tolerance);
    }
    json j = {{"material", c.c.material.name},
              {"E_Pa", c.c.material.E},
              {"poisson_ratio", c.c.material.nu},
              {"density", c.c.material.rho},
              {"points", c.rows.size()},
              {"pass", c.pass()},
              {"worst_error_over_tolerance", worst},
              {"checks", checks}};
    const Point& p0 = c.c.points.front();
    j["radius_m"] = p0.problem.a.radius;
    j["mu"] = p0.problem.friction.mu;
    j["law"] = std::string(law_name(p0.problem.law));
    return j;
}

} // namespace

std::string summary_text(const StudyResult& r) {
    std::string s;
    for (const Curve& c : r.curves) {
        int failed = 0;
        double worst = 0;
        std::set<std::string> checks;
        for (const Row& w : c.rows) {
            failed += !w.pass;
            worst = std::max(worst, w.error / w.tolerance);
            checks.insert(w.check);
        }
        std::string ch;
        for (const auto& k : checks)
            ch += (ch.empty() ? "" : ", ") + k;
        s += fmt::format("test {} {:<16} {:>3} points  {}  worst error/tolerance {:.2g}  ({})\n",
                         c.c.test, c.c.material.name, c.rows.size(), failed ? "FAIL" : "pass",
                         worst, ch);
    }
    s += fmt::format("chung-ooi: {}\n", r.pass() ? "every point within its tolerance"
                                                 : "some points outside their tolerance");
    for (const EngineCurve& e : r.engines)
        for (const Curve& c : r.curves)
            if (c.c.test == e.test && c.c.material.name == e.material) {
                const EngineError x = engine_error(c, e);
                s += fmt::format("engine {:<16} test {} {:<16} max error against the reference: "
                                 "e_n {:.2e}  e_t {:.2e}  spin {:.2e}  rebound angle {:.2e} deg\n",
                                 e.label, e.test, e.material, x.en, x.et, x.spin, x.angle);
            }
    return s;
}

void write_outputs(const Options& opt, StudyResult& r) {
    namespace fs = std::filesystem;
    const FolderLock lock(opt.out_dir, "-o", "chung-ooi.json");
    const fs::path dir = opt.out_dir;
    std::map<int, std::string> csv;
    for (const Curve& c : r.curves) {
        std::string& s = csv[c.c.test];
        if (s.empty()) s = csv_header(columns());
        for (const Row& w : c.rows)
            s += csv_row(columns(), R{c, w});
    }
    for (const auto& [t, s] : csv)
        write_file_atomic((dir / fmt::format("test-{}.csv", t)).string(), s);
    if (!r.engines.empty()) {
        std::string s = "label,test,material,x,en,et,spin,vt,rebound_angle_deg,ref_en,ref_et,"
                        "ref_spin,ref_vt,ref_rebound_angle_deg\n";
        for (const EngineCurve& e : r.engines)
            for (const Curve& c : r.curves) {
                if (e.test != c.c.test || e.material != c.c.material.name) continue;
                for (std::size_t i = 0; i < e.after.size() && i < c.rows.size(); ++i) {
                    const Quantities q = quantities(c.c.points[i], c.rows[i].ref, e.after[i]);
                    const Quantities& f = c.rows[i].q;
                    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", e.label,
                                     c.c.test, c.c.material.name, num(c.rows[i].x), num(q.en),
                                     num(q.et), num(q.spin), num(q.vt), num(q.angle), num(f.en),
                                     num(f.et), num(f.spin), num(f.vt), num(f.angle));
                }
            }
        write_file_atomic((dir / "engines.csv").string(), s);
    }
    if (opt.plot)
        for (auto& [fig, name] : figures(r)) {
            const plot::Rendered rd = plot::render(fig, (dir / name).string());
            if (!rd.drawn) r.plot_message = rd.message;
        }
    json j = {{"study", "chung-ooi"},
              {"source", "Chung & Ooi (2011), Granular Matter 13:643-656, tests 1-8"},
              {"reference_rtol", opt.rtol},
              {"assumptions", assumptions},
              {"pass", r.pass()},
              {"tests", json::array()}};
    std::map<int, json> tests;
    for (const Curve& c : r.curves) {
        json& t = tests[c.c.test];
        if (t.is_null())
            t = {{"test", c.c.test},
                 {"title", c.c.title},
                 {"csv", fmt::format("test-{}.csv", c.c.test)},
                 {"pass", true},
                 {"curves", json::array()}};
        t["pass"] = t["pass"].get<bool>() && c.pass();
        t["curves"].push_back(curve_json(c));
    }
    for (auto& [n, t] : tests)
        j["tests"].push_back(t);
    if (!r.engines.empty()) {
        j["engines"] = json::array();
        for (const EngineCurve& e : r.engines) {
            json je = {{"label", e.label}, {"test", e.test}, {"material", e.material}};
            if (!e.method.empty()) {
                je["method"] = e.method;
                je["steps_per_contact"] = e.steps_per_contact;
            }
            for (const Curve& c : r.curves)
                if (c.c.test == e.test && c.c.material.name == e.material) {
                    const EngineError x = engine_error(c, e);
                    je["max_error"] = {{"restitution", x.en},
                                       {"tangential_restitution", x.et},
                                       {"spin", x.spin},
                                       {"rebound_angle_deg", x.angle}};
                }
            j["engines"].push_back(je);
        }
    }
    if (!r.plot_message.empty()) j["plot"] = r.plot_message;
    write_file_atomic((dir / "chung-ooi.json").string(), j.dump(2));
}

} // namespace demlab::studies::chung_ooi
