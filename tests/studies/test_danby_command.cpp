// `demlab study danby` from the command line: the files it writes and the
// errors it reports.
#include "support.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

using demlab::test::run_demlab;

using demlab::test::slurp;

namespace {} // namespace

TEST_CASE("danby command: a quick N_FM sweep writes points, fits and figures") {
    const auto dir = std::filesystem::temp_directory_path() / "demlab-test-danby-nfm";
    std::filesystem::remove_all(dir);
    const auto r =
        run_demlab("study danby --sweep nfm --quick --methods fe,rk4 -o " + dir.string());
    INFO(r.output);
    REQUIRE(r.status == 0);
    const std::string csv = slurp(dir / "points.csv");
    // header + 2 schemes x 2 cases x 11 N_FM values
    CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 2 * 11);
    CHECK(csv.find("nan") == std::string::npos);
    const auto j = nlohmann::json::parse(slurp(dir / "fits.json"));
    CHECK(j.at("sweep") == "nfm");
    CHECK(j.at("failed_points") == 0);
    CHECK(j.at("nfm_spread").size() == 4);
    CHECK(std::filesystem::exists(dir / "eps_vs_nfm_damped_order4.png.dat"));
    std::filesystem::remove_all(dir);
}

TEST_CASE("danby command: bad flags exit 2 naming the flag") {
    auto r = run_demlab("study danby --sweep bogus -o /tmp/demlab-test-danby-bad");
    CHECK(r.status == 2);
    CHECK(r.output.find("--sweep") != std::string::npos);
    r = run_demlab("study danby --sweep dt --methods fe,nosuch -o /tmp/demlab-test-danby-bad");
    CHECK(r.status == 2);
    CHECK(r.output.find("nosuch") != std::string::npos);
    r = run_demlab("study danby --sweep dt --nfm 0.7 -o /tmp/demlab-test-danby-bad");
    CHECK(r.status == 2);
    CHECK(r.output.find("--nfm") != std::string::npos);
    r = run_demlab("study danby");
    CHECK(r.status == 2);
}
