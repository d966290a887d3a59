// Helpers shared by the tests: paths and running the demlab executable.
#pragma once
#include "common/errors.hpp"
#include "common/scene.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace demlab::test {

inline std::string source_path(const std::string& rel) {
    return std::string(DEMLAB_SOURCE_DIR) + "/" + rel;
}

struct CommandResult {
    int status;
    std::string output; // stdout and stderr together
};

/// The whole content of a file (bytes as stored; "" when it cannot be read).
inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Runs `demlab ARGS` through the shell; returns exit status and output.
inline CommandResult run_demlab(const std::string& args) {
    std::string cmd = std::string(DEMLAB_EXE) + " " + args + " 2>&1";
    CommandResult r{-1, {}};
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf{};
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0)
        r.output.append(buf.data(), n);
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

/// The InputError message parse_scene gives for `text`, or "" when it is accepted.
inline std::string message_of(const std::string& text, const std::string& source = "mem.toml") {
    try {
        parse_scene(text, source);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace demlab::test
