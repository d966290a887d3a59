// The writers keep the command-line contract and never leave a
// complete-looking folder behind a failure.
#include "common/errors.hpp"
#include "common/output.hpp"
#include "common/output_folder.hpp"
#include "common/scene_builder.hpp"

#include "support.hpp"

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

using namespace demlab;
namespace fs = std::filesystem;

using demlab::test::slurp;

namespace {
Scene two_body_scene() {
    return SceneBuilder("t", 2)
        .body("A", 1, 0.1, Vec3::Zero())
        .body("B", infinite_mass, 0.1, Vec3::Zero())
        .contact("A", "B", Linear{1000, 0, EndRule::overlap})
        .build();
}
} // namespace

TEST_CASE("output: trajectory header and rows follow the contract") {
    Trajectory t;
    t.dimension = 2;
    t.ids = {"A", "B"};
    t.push(0.0, {Vec3(1, 2, 0), Vec3(3, 4, 0)}, {Vec3(5, 6, 0), Vec3(7, 8, 0)});
    CHECK(trajectory_csv(t) == "t,A.x,A.y,A.vx,A.vy,B.x,B.y,B.vx,B.vy\n0,1,2,5,6,3,4,7,8\n");
    t.dimension = 3;
    CHECK(trajectory_csv(t).rfind("t,A.x,A.y,A.z,A.vx,A.vy,A.vz,B.x", 0) == 0);
}

TEST_CASE("output: write_result writes three files, NaN as null, no temp left") {
    Scene s = two_body_scene();
    Result r;
    r.trajectory.dimension = 2;
    r.trajectory.ids = {"A", "B"};
    r.trajectory.push(0, {Vec3::Zero(), Vec3::Zero()}, {Vec3::Zero(), Vec3::Zero()});
    Episode e;
    e.pair = s.contacts[0].key(), e.onset = 0.5, e.max_overlap = 1e-3; // still open: separation NaN
    r.episodes = {e};
    r.events = {{0.5, EventKind::onset, e.pair}};
    fs::path dir = fs::temp_directory_path() / "demlab-test-output";
    fs::remove_all(dir);
    write_result(dir.string(), s, r, summary_json(s, r));
    auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
    CHECK(j["contacts"][0]["pair"] == nlohmann::json({"A", "B"}));
    CHECK(j["contacts"][0]["separation"].is_null());
    CHECK(j["cost"].contains("wall_s"));
    CHECK(slurp(dir / "events.csv") == "t,kind,a,b\n0.5,onset,A,B\n");
    int files = 0;
    for (auto& f : fs::directory_iterator(dir)) {
        CHECK(f.path().filename().string().find(".tmp.") == std::string::npos);
        ++files;
    }
    CHECK(files == 3);
    fs::remove_all(dir);
}

TEST_CASE("output: an unwritable folder is an input error naming it") {
    CHECK_THROWS_AS(write_file_atomic("/proc/demlab-no-such/x.csv", "x"), InputError);
}

TEST_CASE("output: a failed rename names the reason, not \"Success\"") {
    const fs::path dir = fs::temp_directory_path() / "demlab-test-output-rename";
    fs::remove_all(dir);
    fs::create_directories(dir / "target" / "occupied"); // a non-empty folder cannot be a file
    try {
        write_file_atomic((dir / "target").string(), "x");
        FAIL("no error");
    } catch (const InputError& e) {
        const std::string m = e.what();
        INFO(m);
        CHECK(m.find("cannot rename into place") != std::string::npos);
        CHECK(m.find("Success") == std::string::npos);
        CHECK(m.find("Is a directory") != std::string::npos);
    }
    for (const auto& e : fs::directory_iterator(dir))
        CHECK(e.path().filename().string().find(".tmp.") == std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("output: write_result replaces an old result whole, and keeps it on a refusal") {
    Scene s = two_body_scene();
    Result r;
    r.trajectory.dimension = 2;
    r.trajectory.ids = {"A", "B"};
    r.trajectory.push(0, {Vec3::Zero(), Vec3::Zero()}, {Vec3::Zero(), Vec3::Zero()});
    const fs::path dir = fs::temp_directory_path() / "demlab-test-output-swap";
    fs::remove_all(dir);
    nlohmann::json first = summary_json(s, r);
    first["run"] = 1;
    write_result(dir.string() + "/", s, r, first); // a trailing separator too
    r.trajectory.push(1, {Vec3::Ones(), Vec3::Zero()}, {Vec3::Zero(), Vec3::Zero()});
    nlohmann::json second = summary_json(s, r);
    second["run"] = 2;
    write_result(dir.string(), s, r, second);
    CHECK(nlohmann::json::parse(slurp(dir / "summary.json"))["run"] == 2);
    CHECK(slurp(dir / "trajectory.csv") == trajectory_csv(r.trajectory));
    // Nothing left beside it.
    for (const auto& e : fs::directory_iterator(dir.parent_path()))
        CHECK(e.path().filename().string().rfind("demlab-test-output-swap.", 0) != 0);

    // A foreign file: refused, the old result and the file untouched.
    std::ofstream(dir / "notes.txt") << "mine";
    nlohmann::json third = summary_json(s, r);
    third["run"] = 3;
    CHECK_THROWS_WITH(write_result(dir.string(), s, r, third),
                      Catch::Contains("notes.txt") && Catch::Contains("new or empty folder"));
    CHECK(nlohmann::json::parse(slurp(dir / "summary.json"))["run"] == 2);
    CHECK(slurp(dir / "notes.txt") == "mine");
    for (const auto& e : fs::directory_iterator(dir.parent_path()))
        CHECK(e.path().filename().string().rfind("demlab-test-output-swap.", 0) != 0);
    fs::remove_all(dir);
}

TEST_CASE("output: a study folder's lock makes a second writer wait, and drops the marker") {
    const fs::path dir = fs::temp_directory_path() / "demlab-test-output-lock";
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "study.json") << "{}";
    std::atomic<bool> second_in{false};
    std::thread second;
    {
        const FolderLock first(dir.string(), "-o", "study.json");
        CHECK_FALSE(fs::exists(dir / "study.json")); // removed once locked
        second = std::thread([&] {
            const FolderLock again(dir.string(), "-o", "study.json");
            second_in = true;
        });
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        CHECK_FALSE(second_in.load()); // still waiting for the first
    }
    second.join();
    CHECK(second_in.load());
    fs::remove_all(dir);
}
