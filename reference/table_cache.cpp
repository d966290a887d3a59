#include "reference/table_cache.hpp"

#include "common/errors.hpp"
#include "common/hash.hpp"
#include "reference/table_builder.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

namespace demlab::reference {

namespace fs = std::filesystem;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Speed a body can reach from its own energy.
double body_speed(const Scene& scene, const Body& b) {
    const double g = scene.gravity.norm();
    const double v = b.v.norm();
    if (g == 0 || b.fixed()) return v;
    const Vec3 down = scene.gravity / g;
    // Lowest reachable height: the highest wall below the body that faces up.
    double drop = std::numeric_limits<double>::infinity();
    for (const Wall& w : scene.walls) {
        if (w.normal.dot(down) >= 0) continue; // does not hold the body up
        const double dist = (b.x - w.point).dot(w.normal);
        if (dist < 0) continue;
        drop = std::min(drop, dist / -w.normal.dot(down));
    }
    if (!std::isfinite(drop)) return v + g * scene.end_time;
    return std::sqrt(v * v + 2 * g * drop);
}

std::string params_text(const table::Identity& id) {
    std::string s;
    for (const auto& [n, v] : id.params)
        s += fmt::format("{}{}={}", s.empty() ? "" : ",", n, v);
    return s;
}

} // namespace

std::string default_cache_dir() {
    return "build/tables";
}

double speed_bound(const Scene& scene, const Contact& c) {
    double s = body_speed(scene, scene.bodies[static_cast<std::size_t>(c.a)]);
    if (!c.b_is_wall) s += body_speed(scene, scene.bodies[static_cast<std::size_t>(c.b)]);
    return 1.25 * s;
}

std::string cache_file(const TablePlan& plan, const Law& law, double m_eff, double v_max) {
    const table::Identity id = table::identify(law, m_eff);
    const double tdt = plan.table_dt > 0 ? plan.table_dt : plan.dt;
    // A speed-dependent law's tables hold a family: its speeds and nodes.
    const std::string family = table::normalise_family(law, m_eff).speed_free()
                                   ? std::string()
                                   : fmt::format("|family{}", plan.lambda_nodes) +
                                         (plan.curve ? fmt::format("|{}", v_max) : std::string());
    const std::string key =
        plan.curve ? fmt::format("curve|v{}|{}|{}|{}|{}{}", table::cache_generation, id.law,
                                 params_text(id), table::to_string(id.end), m_eff, family)
                   : fmt::format("motion|v{}|{}|{}|{}|{}|{}|{}|{}{}", table::cache_generation,
                                 id.law, params_text(id), table::to_string(id.end), m_eff, tdt,
                                 v_max, plan.accuracy, family);
    const std::string dir = plan.cache_dir.empty() ? default_cache_dir() : plan.cache_dir;
    return (fs::path(dir) /
            fmt::format("{}-{}-{:016x}.dlt", plan.curve ? "curve" : "motion", id.law, fnv1a64(key)))
        .string();
}

table::TableSet prepare_tables(const Scene& scene, const TablePlan& plan) {
    if (!(plan.dt > 0)) throw InputError(fmt::format("--dt = {}: expected > 0", plan.dt));
    const double tdt = plan.table_dt > 0 ? plan.table_dt : plan.dt;
    table::TableSet ts;
    ts.kind = plan.curve ? table::TableSet::Kind::curve : table::TableSet::Kind::motion;
    ts.table_dt = plan.curve ? 0 : tdt;
    const std::size_t n = scene.contacts.size();
    if (!plan.files.empty() && plan.files.size() != 1 && plan.files.size() != n)
        throw InputError(fmt::format("--table: {} files for the {} contacts of {} (give one "
                                     "per contact, in scene order, or one for all)",
                                     plan.files.size(), n, scene.source));
    std::map<std::string, std::size_t> done; // file -> first contact using it
    for (std::size_t i = 0; i < n; ++i) {
        const Contact& c = scene.contacts[i];
        const bool speed_free =
            table::normalise_family(c.law, c.m_eff).speed_free(); // unsupported law: named error
        const bool given = !plan.files.empty();
        const double v_max = plan.v_max > 0 ? plan.v_max : speed_bound(scene, c);
        const std::string file = given            ? plan.files[plan.files.size() == 1 ? 0 : i]
                                 : plan.use_cache ? cache_file(plan, c.law, c.m_eff, v_max)
                                                  : std::string();
        ts.sources.push_back(file.empty() ? "built in memory" : file);
        if (!file.empty()) {
            auto it = done.find(file);
            if (it != done.end()) {
                ts.motion.push_back(plan.curve ? nullptr : ts.motion[it->second]);
                ts.curves.push_back(plan.curve ? ts.curves[it->second] : nullptr);
                ts.families.push_back(plan.curve ? ts.families[it->second] : nullptr);
                continue;
            }
            done.emplace(file, i);
        }
        const auto t0 = std::chrono::steady_clock::now();
        const bool exists = !file.empty() && fs::exists(file);
        if (given && !exists)
            throw InputError(fmt::format("--table: file '{}' does not exist", file));
        if (plan.curve) {
            std::shared_ptr<const table::Curve> curve;
            auto family = std::make_shared<table::CurveFamily>();
            if (exists) {
                curve = std::make_shared<const table::Curve>(table::read_curve(file, family.get()));
                ts.load_seconds += seconds_since(t0), ++ts.loaded;
            } else {
                if (speed_free) {
                    curve = std::make_shared<const table::Curve>(build_curve(c.law, c.m_eff));
                } else {
                    *family = build_curve_family(c.law, c.m_eff, v_max, plan.lambda_nodes);
                    curve = std::make_shared<const table::Curve>(family->curves.back());
                }
                if (!file.empty()) {
                    fs::create_directories(fs::path(file).parent_path());
                    table::write_curve(file, *curve, family.get());
                }
                ts.build_seconds += seconds_since(t0), ++ts.built;
            }
            ts.families.push_back(family->empty() ? nullptr : std::move(family));
            if (plan.verbose)
                fmt::print(stderr, "demlab: table-curve {} for {}-{}: {}\n",
                           exists ? "read" : "built", scene.bodies[c.a].id, scene.id_b(c),
                           file.empty() ? "(in memory)" : file);
            ts.curves.push_back(std::move(curve));
            ts.motion.push_back(nullptr);
            continue;
        }
        std::shared_ptr<const table::MotionTable> t;
        if (exists) {
            t = std::make_shared<const table::MotionTable>(table::read_motion_table(file));
            ts.load_seconds += seconds_since(t0), ++ts.loaded;
        } else {
            MotionSpec spec{c.law, c.m_eff, tdt, v_max};
            spec.accuracy = plan.accuracy;
            spec.lambda_nodes = plan.lambda_nodes;
            t = std::make_shared<const table::MotionTable>(build_motion_table(spec));
            if (!file.empty()) {
                fs::create_directories(fs::path(file).parent_path());
                table::write_motion_table(file, *t);
            }
            ts.build_seconds += seconds_since(t0), ++ts.built;
        }
        if (plan.verbose)
            fmt::print(stderr,
                       "demlab: table {} for {}-{}: {} x {} + {} x {} nodes, v_max {} m/s, "
                       "accuracy {:.2g} (asked {:.2g}), {}\n",
                       exists ? "read" : "built", scene.bodies[c.a].id, scene.id_b(c),
                       t->contact.x.n, t->contact.v.n, t->onset.x.n, t->onset.v.n, t->v_max,
                       t->accuracy(), t->requested_accuracy, file.empty() ? "(in memory)" : file);
        ts.motion.push_back(std::move(t));
        ts.curves.push_back(nullptr);
        ts.families.push_back(nullptr);
    }
    return ts;
}

} // namespace demlab::reference
