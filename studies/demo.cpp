// The headline demo (studies/demo.hpp).
#include "studies/demo.hpp"

#include "common/errors.hpp"
#include "common/output.hpp"
#include "common/scene.hpp"
#include "dem/engine.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace demlab::studies {

std::vector<DemoScene> run_demo(const DemoOptions& opt) {
    namespace fs = std::filesystem;
    std::vector<DemoScene> out;
    for (const std::string& name : opt.scenes) {
        const fs::path file = fs::path(opt.scenes_dir) / (name + ".toml");
        if (!fs::exists(file))
            throw InputError(fmt::format("--scenes {}: no {} there (expected the bundled scenes; "
                                         "run from the repository root or pass --scenes)",
                                         opt.scenes_dir, file.filename().string()));
        const Scene scene = read_scene(file.string());
        TradeoffOptions t;
        t.out_dir = (fs::path(opt.out_dir) / name).string();
        t.targets = opt.targets;
        t.max_rungs = opt.max_rungs;
        t.repeats = opt.repeats;
        t.verbose = opt.verbose;
        t.methods = opt.methods;
        if (t.methods.empty()) {
            // Every classic scheme and the table methods that read the
            // normalised curve (built once per contact type, 0.04 s); the
            // motion-table methods build a table per step (seconds each):
            // `demlab tradeoff` runs them by default, the demo on request.
            for (const dem::SchemeInfo& s : dem::schemes())
                t.methods.emplace_back(s.name);
            t.methods.emplace_back("table-curve");
            t.methods.emplace_back("table-curve-strang");
        }
        if (opt.verbose) fmt::print(stderr, "demo: {}\n", name);
        out.push_back({name, t.out_dir, run_tradeoff(scene, t)});
    }
    return out;
}

namespace {
struct Row {
    std::size_t point;
    double ratio;
};
} // namespace

std::string demo_table(const std::vector<DemoScene>& scenes, const DemoOptions& opt) {
    std::string s;
    for (const DemoScene& d : scenes) {
        const TradeoffResult& r = d.result;
        const auto pts = pareto_points(r.points, false);
        s += fmt::format("\n{} ({} error; reference: {:.4g} evaluations, {:.3g} s)\n", d.scene,
                         to_string(r.measure), r.reference_cost, r.reference_wall_s);
        s += fmt::format("  {:>7}  {:<12} {:>10} {:>10} {:>11} {:>10} {:>8}\n", "target", "method",
                         "step, s", "error", "evals", "wall, s", "ratio");
        std::vector<std::string> methods;
        for (const auto& m : r.methods)
            methods.push_back(m.method);
        for (double target : opt.targets) {
            std::vector<Row> rows;
            for (const std::string& m : methods)
                if (auto i = cheapest_of(pts, m, target)) rows.push_back({*i, 0});
            if (rows.empty()) {
                s += fmt::format("  {:>7.0e}  no method reaches it\n", target);
                continue;
            }
            std::sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
                return r.points[a.point].cost < r.points[b.point].cost;
            });
            const double cheapest = r.points[rows.front().point].cost;
            for (std::size_t k = 0; k < rows.size(); ++k) {
                const TradeoffPoint& p = r.points[rows[k].point];
                const bool table = p.method.rfind("table", 0) == 0;
                if (static_cast<int>(k) >= opt.rows_per_target && !table) continue;
                s += fmt::format(
                    "  {:>7}  {:<12} {:>10.3g} {:>10.3g} {:>11.4g} {:>10.3g} {:>8.3g}\n",
                    k == 0 ? fmt::format("{:.0e}", target) : std::string(), p.method, p.dt, p.error,
                    p.cost, p.wall_s, p.cost / cheapest);
            }
        }
        s += fmt::format("  plots: {}/tradeoff.png, tradeoff-wall.png\n", d.dir);
    }
    return s;
}

} // namespace demlab::studies
