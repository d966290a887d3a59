// Bad table files through the command line: `demlab run --method table
// --table FILE` and `demlab table show FILE` with a truncated file, a file
// of another format version, a corrupted one, a folder, a file of the other
// kind, and tables built for another law, parameter, mass, end rule or step
// than the scene's contact. Each must exit 2 naming the file and what was
// expected, and leave no output folder behind. One table and one curve are
// built (coarse) for danby_elastic's contact; the other files are edits of
// them.
#include "bad_input.hpp"

#include "support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

using demlab::test::expect_bad_input;
using demlab::test::fresh_path;
using demlab::test::run_demlab;
namespace fs = std::filesystem;

using demlab::test::slurp;

namespace {

std::string spit(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return path;
}

/// The file with its JSON header edited (the length field kept consistent).
std::string edit_header(const std::string& b, const std::function<void(nlohmann::json&)>& f) {
    std::uint64_t hl = 0;
    std::memcpy(&hl, b.data() + 16, 8);
    nlohmann::json h = nlohmann::json::parse(b.substr(24, hl));
    f(h);
    const std::string text = h.dump(1);
    std::string out = b.substr(0, 24);
    const std::uint64_t n = text.size();
    std::memcpy(out.data() + 16, &n, 8);
    return out + text + b.substr(24 + hl);
}

} // namespace

TEST_CASE("bad tables: run --table and table show refuse every bad file by name") {
    const fs::path dir = fresh_path("tables");
    fs::create_directories(dir);
    const std::string scene = demlab::test::source_path("data/scenes/danby_elastic.toml");
    const std::string motion = (dir / "motion.dlt").string(), curve = (dir / "curve.dlt").string();
    // Coarse tables for the scene's one contact at dt = 1e-5 s.
    auto built = run_demlab("table build --scene " + scene +
                            " --dt 1e-5 --grid-dx 0.2 --grid-dv 1 -o " + motion);
    INFO(built.output);
    REQUIRE(built.status == 0);
    built = run_demlab("table build --scene " + scene + " --curve -o " + curve);
    REQUIRE(built.status == 0);

    // A fixed grid of 3 rate cells once gave an onset grid of 3 nodes: the
    // build read past it (ASan) and wrote a file its reader refused.
    const std::string coarse = (dir / "coarse.dlt").string();
    built = run_demlab("table build --law linear --k 1000 --c 0 --mass 1 --dt 0.01 --vmax 1 "
                       "--grid-dx 1e-2 --grid-dv 1 -o " +
                       coarse);
    CHECK(built.status == 0);
    CHECK(run_demlab("table show " + coarse).status == 0);

    // The good files are accepted (so the refusals below are the edits').
    const std::string out = fresh_path("tables-ok");
    auto ok =
        run_demlab("run " + scene + " --method table --dt 1e-5 --table " + motion + " -o " + out);
    INFO(ok.output);
    CHECK(ok.status == 0);
    CHECK(fs::exists(fs::path(out) / "summary.json"));

    const std::string good = slurp(motion);
    auto file = [&](const std::string& name, const std::string& bytes) {
        return spit((dir / name).string(), bytes);
    };
    // Format version 2 (no curve family) is still read: the same table with
    // the version field and header key set to 2 runs as the version 3 file.
    {
        std::string v2 = edit_header(good, [](nlohmann::json& h) { h["format_version"] = 2; });
        v2[8] = 2;
        const std::string t_v2 = file("v2.dlt", v2);
        const std::string out2 = fresh_path("tables-v2");
        auto r2 = run_demlab("run " + scene + " --method table --dt 1e-5 --table " + t_v2 + " -o " +
                             out2);
        INFO(r2.output);
        CHECK(r2.status == 0);
        CHECK(slurp((fs::path(out2) / "trajectory.csv").string()) ==
              slurp((fs::path(out) / "trajectory.csv").string()));
        fs::remove_all(out2);
    }
    std::string version = good;
    version[8] = 1;
    std::string flipped = good;
    flipped[flipped.size() - 3] ^= 0x40;
    const std::string t_half = file("half.dlt", good.substr(0, good.size() / 2));
    const std::string t_prefix = file("prefix.dlt", good.substr(0, 10));
    const std::string t_version = file("version.dlt", version);
    std::string newer = good;
    newer[8] = 4;
    const std::string t_newer = file("newer.dlt", newer);
    const std::string t_flipped = file("flipped.dlt", flipped);
    const std::string t_hversion =
        file("hversion.dlt", edit_header(good, [](nlohmann::json& h) { h["format_version"] = 1; }));
    const std::string t_k =
        file("k.dlt", edit_header(good, [](nlohmann::json& h) { h["params"]["k"] = 2e5; }));
    const std::string t_mass =
        file("mass.dlt", edit_header(good, [](nlohmann::json& h) { h["m_eff"] = 1.0; }));
    const std::string t_law =
        file("law.dlt", edit_header(good, [](nlohmann::json& h) { h["law"] = "linear"; }));
    const std::string t_end =
        file("end.dlt", edit_header(good, [](nlohmann::json& h) { h["end"] = "force"; }));

    const std::string run = "run " + scene + " -o {out} --method table --dt 1e-5 --table ";
    expect_bad_input({
        {run + t_half, {t_half, "truncated"}},
        {run + t_prefix, {t_prefix, "truncated", "at least 24"}},
        {run + t_version,
         {t_version, "format version 1, expected 3", "rebuild", "demlab table build --law hertz"}},
        {run + t_hversion, {t_hversion, "format_version", "expected 3"}},
        {run + t_newer, {t_newer, "format version 4, expected 3", "newer demlab"}},
        {run + t_flipped, {t_flipped, "checksum"}},
        {run + t_k, {t_k, "does not match", "parameter k: table 200000, scene 100000"}},
        {run + t_mass, {t_mass, "does not match", "effective mass: table 1 kg"}},
        {run + t_law, {t_law, "does not match", "law: table 'linear', scene 'hertz'"}},
        {run + t_end, {t_end, "does not match", "end rule: table 'force', scene 'overlap'"}},
        {"run " + scene + " -o {out} --method table --dt 2e-5 --table " + motion,
         {motion, "does not match", "step: table 1e-05 s", "2e-05 s"}},
        {run + curve, {curve, "holds a 'curve' table, expected a 'motion' table"}},
        {"run " + scene + " -o {out} --method table-curve --dt 1e-5 --table " + motion,
         {motion, "holds a 'motion' table, expected a 'curve' table"}},
        {run + "{dir}", {"{dir}", "is a folder"}},
        {run + "{missing}", {"--table", "{missing}", "does not exist"}},
        {run + "{scene}", {"{scene}", "not a demlab table file"}},
        {run + motion + " --table " + motion, {"--table", "2 files for the 1 contacts"}},
        {"table show " + t_half, {t_half, "truncated"}},
        {"table show " + t_version, {t_version, "format version 1, expected 3"}},
        {"table show " + t_flipped, {t_flipped, "checksum"}},
    });
    fs::remove_all(out);
    fs::remove_all(dir);
}

TEST_CASE("bad tables: table build refuses scales it cannot integrate, before any CVODE call") {
    // Each of these reached CVODE before (exit 3 with raw "[CVODE ERROR]"
    // lines on stderr) or built a table of nonsense (x <= 4e118 m, exit 0).
    // Now: exit 2 naming the flags and the expected range, no CVODE text.
    const std::string base = "table build --law hertz -o {out} ";
    const std::string k = "--k 1e5 ", mass = "--mass 0.004 ", dt = "--dt 1e-5 ", vmax = "--vmax 5 ";
    expect_bad_input({
        {base + k + mass + vmax + "--dt 1e300", {"--dt = 1e+300", "expected a table step within"}},
        {base + k + mass + vmax + "--dt 1e-300", {"--dt = 1e-300", "expected a table step within"}},
        {base + k + mass + dt + "--vmax 1e300", {"--vmax 1e+300", "expected within 1e-100"}},
        {base + k + mass + dt + "--vmax 1e-300", {"--vmax 1e-300", "expected within 1e-100"}},
        {base + k + dt + vmax + "--mass 1e-300", {"--mass 1e-300", "expected within 1e-100"}},
        {base + k + dt + vmax + "--mass 1e300", {"--mass 1e+300", "expected within 1e-100"}},
        {base + mass + dt + vmax + "--k 1e300", {"--k 1e+300", "expected within 1e-100"}},
        {base + mass + dt + vmax + "--k 1e-300", {"--k 1e-300", "expected within 1e-100"}},
        {base + k + mass + dt + vmax + "--grid-dx 1e300", {"--grid-dx = 1e+300", "at most 1e3"}},
        {base + k + mass + dt + vmax + "--grid-dv 1e300", {"--grid-dv = 1e+300", "at most 1e3"}},
    });
}

TEST_CASE("bad tables: speed-dependent laws: a family built, a slower one refused at run time, "
          "the unserved named") {
    // danby_damped with its damping given (c = 16.7273: e = 0.8 at 4 m/s)
    // instead of calibrated, so that the table built from it matches the run's.
    const fs::path dir = fresh_path("tables-kk");
    fs::create_directories(dir);
    std::string text = slurp(demlab::test::source_path("data/scenes/danby_damped.toml"));
    auto swap = [&](const std::string& from, const std::string& to) {
        const std::size_t at = text.find(from);
        REQUIRE(at != std::string::npos);
        text.replace(at, from.size(), to);
    };
    swap("restitution = 0.8\nimpact_speed = 4.0", "c = 16.7273");
    const std::string scene = spit((dir / "kk.toml").string(), text);
    const std::string fam = (dir / "family.dlt").string(), slow = (dir / "slow.dlt").string();
    // The scene's contact (its damping calibrated to e = 0.8 at 4 m/s): a
    // family to its speed bound (5 m/s), and one to 1 m/s.
    auto built = run_demlab("table build --scene " + scene + " --curve --lambda-nodes 9 -o " + fam);
    INFO(built.output);
    REQUIRE(built.status == 0);
    CHECK(built.output.find("family of 9 normalised curves of kuwabara-kono") != std::string::npos);
    REQUIRE(
        run_demlab("table build --scene " + scene + " --curve --vmax 1 --lambda-nodes 5 -o " + slow)
            .status == 0);
    const auto shown = run_demlab("table show " + fam);
    CHECK(shown.status == 0);
    CHECK(shown.output.find("\"family\"") != std::string::npos);
    const std::string out = fresh_path("tables-kk-run");
    auto ok = run_demlab("run " + scene + " --method table-curve --dt 2.8e-5 --table " + fam +
                         " -o " + out);
    INFO(ok.output);
    CHECK(ok.status == 0);
    const auto summary = nlohmann::json::parse(slurp((fs::path(out) / "summary.json").string()));
    CHECK(summary["contacts"][0]["restitution"].get<double>() == Approx(0.8).margin(1e-5));
    CHECK(summary["contacts"][0]["impact_speed"].get<double>() == Approx(4.0).margin(1e-3));
    fs::remove_all(out);
    // An impact at 4 m/s on a family to 1 m/s: a numerical failure (exit 3)
    // naming the speed, never an extrapolation.
    auto fast = run_demlab("run " + scene + " --method table-curve --dt 2.8e-5 --table " + slow +
                           " -o " + out);
    INFO(fast.output);
    CHECK(fast.status == 3);
    CHECK(fast.output.find("impact speed 4 m/s") != std::string::npos);
    CHECK(!fs::exists(fs::path(out) / "summary.json"));
    fs::remove_all(out);

    const std::string kk = "table build --law kuwabara-kono --k 1e5 --c 16.7 --mass 0.004 ";
    // general with e = -1/5: lambda grows without bound as the impact slows.
    const std::string general =
        "table build --law general --k 1e5 --alpha 1.5 --c 1 --beta 0 --gamma 1 --mass 0.004 ";
    swap("law = \"kuwabara-kono\"", "law = \"general\"\nalpha = 1.5\nbeta = 0.0\ngamma = 1.0");
    swap("c = 16.7273", "c = 1.0");
    const std::string neg_scene = spit((dir / "negative.toml").string(), text);
    expect_bad_input({
        {kk + "--curve -o {out}", {"--vmax", "kuwabara-kono", "impact speed"}},
        {kk + "--curve --vmax 5 --lambda-nodes 3 -o {out}", {"--lambda-nodes = 3", "4 to 4097"}},
        {general + "--curve --vmax 5 -o {out}",
         {"'general'", "v0^-0.2", "negative power", "slow impacts"}},
        {general + "--dt 1e-5 --vmax 5 -o {out}", {"'general'", "slow impacts"}},
        {"run " + neg_scene + " --method table-curve --dt 1e-5 -o {out}",
         {"'general'", "slow impacts"}},
        {"run " + neg_scene + " --method table --dt 1e-5 -o {out}", {"'general'", "slow impacts"}},
    });
    fs::remove_all(dir);
}
