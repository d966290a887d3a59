// Zhang & Whiten (1998) examples with the table method against the reference
// solver: their error envelopes (Fig. 6: +-0.02 m for example 1 at dt 0.01;
// Fig. 11: +-0.04 m for example 2 at dt 0.001 until the multiple contact),
// the order in dt of eqs. 15-16 (first) against the symmetric splitting of
// gravity (second), and the study's own pieces (multiple-contact detection,
// the run plan). Tables are built at a coarse accuracy into a cache folder
// of the system's temporary directory (a few seconds on a first run).
#include "common/errors.hpp"
#include "dem/engine.hpp"
#include "reference/solver.hpp"
#include "reference/table_cache.hpp"
#include "studies/zhang_whiten.hpp"
#include "support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <memory>

using namespace demlab;
namespace zw = demlab::studies::zw;

namespace {

std::string cache() {
    return (std::filesystem::temp_directory_path() / "demlab-test-tables").string();
}

Scene example(int n) {
    return read_scene(test::source_path(n == 1 ? "data/scenes/zhang_whiten_1.toml"
                                               : "data/scenes/zhang_whiten_2.toml"));
}

Result table_run(const Scene& scene, const std::string& method, double dt, double accuracy) {
    reference::TablePlan plan;
    plan.curve = dem::table_uses_curves(method);
    plan.dt = dt;
    plan.accuracy = accuracy;
    plan.cache_dir = cache();
    plan.verbose = false;
    dem::Options o;
    o.method = method;
    o.dt = dt;
    o.tables = std::make_shared<const table::TableSet>(reference::prepare_tables(scene, plan));
    return dem::run(scene, o);
}

double max_error(const Result& run, const Result& ref, double before = INFINITY) {
    const std::vector<double> e = zw::error_series(run, ref);
    double m = 0;
    for (std::size_t s = 0; s < e.size(); ++s)
        if (run.trajectory.t[s] < before) m = std::max(m, e[s]);
    return m;
}

} // namespace

TEST_CASE("Zhang-Whiten example 1: the table method at dt 0.01 stays in the paper's +-0.02 m",
          "[zhang-whiten]") {
    const Scene s = example(1);
    const Result ref = reference::solve(s, reference::Options{});
    const Result paper = table_run(s, "table", 0.01, 1e-4);
    const Result strang = table_run(s, "table-strang", 0.01, 1e-4);
    const double e_paper = max_error(paper, ref), e_strang = max_error(strang, ref);
    INFO("table " << e_paper << " m, table-strang " << e_strang << " m");
    CHECK(e_paper <= 0.02);  // measured 0.0142 (1e-5 tables), their Fig. 6 envelope 0.02
    CHECK(e_strang <= 1e-3); // measured 1.3e-4 (1e-5 tables), 2e-4 (1e-3 tables)
    CHECK(paper.episodes.size() == ref.episodes.size());
    // Force summation at the same step is far outside (their motivation).
    dem::Options fe;
    fe.method = "fe";
    fe.dt = 0.01;
    CHECK(max_error(dem::run(s, fe), ref) > 0.5); // measured 1.73
}

TEST_CASE("Zhang-Whiten example 1: eqs. 15-16 are first order in dt, the Strang split second",
          "[zhang-whiten]") {
    const Scene s = example(1);
    const Result ref = reference::solve(s, reference::Options{});
    const double p1 = max_error(table_run(s, "table", 0.1, 1e-4), ref);
    const double p2 = max_error(table_run(s, "table", 0.01, 1e-4), ref);
    const double s1 = max_error(table_run(s, "table-strang", 0.1, 1e-4), ref);
    const double s2 = max_error(table_run(s, "table-strang", 0.01, 1e-4), ref);
    const double order_paper = std::log10(p1 / p2), order_strang = std::log10(s1 / s2);
    INFO("orders over dt 0.1 -> 0.01: table " << order_paper << ", table-strang " << order_strang);
    CHECK(order_paper == Approx(1.0).margin(0.2)); // measured 0.95
    CHECK(order_strang > 1.7);                     // measured 1.99
}

TEST_CASE("Zhang-Whiten example 2: the table method at dt 0.001 stays in +-0.04 m until the "
          "multiple contact",
          "[zhang-whiten]") {
    const Scene s = example(2);
    const Result ref = reference::solve(s, reference::Options{});
    const double t_multi = zw::first_multiple_contact(ref);
    REQUIRE(std::isfinite(t_multi));
    CHECK(t_multi > 6.0); // "near the end" of the 8 s run: measured 6.435 s
    const Result r = table_run(s, "table", 0.001, 1e-3);
    const double before = max_error(r, ref, t_multi);
    INFO("max error before t = " << t_multi << " s: " << before << " m");
    CHECK(before <= 0.04); // measured 0.0067 with 1e-3 tables, 0.0043 with 1e-5 tables
    CHECK(r.episodes.size() == ref.episodes.size());
}

TEST_CASE("first_multiple_contact finds two open contacts sharing a body", "[zhang-whiten]") {
    const PairKey pairs[] = {{0, 1, false}, {1, 0, true}, {2, 0, true}}; // A-B, B-wall, C-wall
    auto ep = [&](int c, double on, double off) {
        Episode e;
        e.pair = pairs[c];
        e.onset = on;
        e.separation = off;
        return e;
    };
    Result r;
    // B on the wall [1, 2]; A-B [3, 4]: apart. C on the wall [1.5, 5]: shares no body with B.
    r.episodes = {ep(1, 1, 2), ep(0, 3, 4), ep(2, 1.5, 5)};
    CHECK(std::isnan(zw::first_multiple_contact(r)));
    // B on the wall again [3.5, 6] while A-B is open (3 .. 4): first at 3.5.
    r.episodes.push_back(ep(1, 3.5, 6));
    CHECK(zw::first_multiple_contact(r) == 3.5);
    // An episode still open at the end (separation NaN) counts as open.
    r.episodes.push_back(ep(0, 2.5, demlab::nan));
    r.episodes.push_back(ep(1, 2.75, 2.8));
    CHECK(zw::first_multiple_contact(r) == 2.75);
}

TEST_CASE("The study plans the paper's runs on both examples", "[zhang-whiten]") {
    auto has = [](const std::vector<zw::Run>& runs, const std::string& m, double dt) {
        for (const auto& r : runs)
            if (r.method == m && std::abs(r.dt - dt) < 1e-12) return true;
        return false;
    };
    const auto one = zw::plan_runs(1, false), two = zw::plan_runs(2, false);
    for (double dt : {0.1, 0.01, 0.001})
        CHECK(has(one, "table", dt));
    for (double dt : {0.1, 0.01, 0.001, 1e-4})
        CHECK(has(one, "fe", dt));
    CHECK(has(two, "table", 0.001));
    CHECK(has(two, "fe", 1e-5));
    CHECK(!has(two, "rk4", 1e-4));
    const auto full = zw::plan_runs(2, true);
    for (const auto& info : dem::schemes())
        CHECK(has(full, std::string(info.name), 1e-4));
}
