// Table-driven bad-input cases for the demlab executable: each command line
// must exit 2 (bad input) with every expected fragment in its message, no
// sanitizer or internal-error report, and must not create its output path.
#pragma once
#include "support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace demlab::test {

struct BadInput {
    std::string args;                   // demlab's arguments, with the placeholders below
    std::vector<std::string> fragments; // each must be in the output (placeholders too)
};

/// A fresh, absent path in the temp folder, unique to this process.
inline std::string fresh_path(const std::string& tag) {
    namespace fs = std::filesystem;
    const fs::path p =
        fs::temp_directory_path() / ("demlab-test-bad-" + tag + "-" + std::to_string(::getpid()));
    fs::remove_all(p);
    return p.string();
}

/// Replaces {scene} (a small valid scene), {dir} (a folder where a file is
/// expected), {missing} (an absent file) and {out} (the output path, which
/// must not exist afterwards), plus any extra pairs given.
inline std::string expand(std::string s,
                          const std::vector<std::pair<std::string, std::string>>& v) {
    for (const auto& [key, value] : v)
        for (std::size_t at; (at = s.find(key)) != std::string::npos;)
            s.replace(at, key.size(), value);
    return s;
}

inline void expect_bad_input(const std::vector<BadInput>& cases,
                             std::vector<std::pair<std::string, std::string>> extra = {}) {
    namespace fs = std::filesystem;
    const std::string out = fresh_path("out");
    extra.insert(extra.end(), {{"{scene}", source_path("data/scenes/danby_elastic.toml")},
                               {"{dir}", source_path("data/scenes")},
                               {"{missing}", fresh_path("missing") + ".toml"},
                               {"{out}", out}});
    for (const BadInput& c : cases) {
        const std::string args = expand(c.args, extra);
        const CommandResult r = run_demlab(args);
        INFO("demlab " << args << "\n" << r.output);
        CHECK(r.status == 2);
        for (const std::string& f : c.fragments)
            CHECK(r.output.find(expand(f, extra)) != std::string::npos);
        CHECK(r.output.find("internal error") == std::string::npos);
        CHECK(r.output.find("Sanitizer") == std::string::npos);
        CHECK(r.output.find("runtime error") == std::string::npos);
        CHECK(r.output.find("[CVODE") == std::string::npos); // CVODE never prints
        CHECK_FALSE(fs::exists(out));
        fs::remove_all(out);
    }
}

} // namespace demlab::test
