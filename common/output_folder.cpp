// Staged result folders and locked study folders (see the header).
#include "common/output_folder.hpp"

#include "common/errors.hpp"

#include <fmt/core.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <random>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

namespace demlab {
namespace fs = std::filesystem;

namespace {

// The files a run or reference puts in a result folder (the many-body run's
// too), and the temporary names of write_file_atomic: an existing folder
// holding only these may be replaced.
bool result_entry(const std::string& name) {
    static const std::array<const char*, 14> files = {
        "trajectory.csv", "events.csv", "summary.json", "energy.csv", "particles.pvd",
        "checkpoint.bin",
        // many-body folders: every episode, and a run's score (cli/run_many_score.cpp)
        "episodes.csv", "error.csv", "error.png", "error.png.dat", "error.png.gp",
        "observables.png", "observables.png.dat", "observables.png.gp"};
    for (const char* f : files)
        if (name == f) return true;
    return name.find(".tmp.") != std::string::npos;
}

// particles/: the VTK frames of a run (.vtp files and their temporaries only).
bool vtk_folder(const fs::path& p) {
    std::error_code ec;
    if (p.filename() != "particles" || !fs::is_directory(p, ec)) return false;
    for (const auto& e : fs::directory_iterator(p, ec)) {
        const std::string name = e.path().filename().string();
        if (e.path().extension() != ".vtp" && name.find(".tmp.") == std::string::npos) return false;
    }
    return !ec;
}

// The first ancestor of p that exists and is not a folder (empty if none):
// "x/y/z" under a file x/y cannot be created, and saying which is the help.
fs::path file_in_the_way(const fs::path& p) {
    std::error_code ec;
    for (fs::path q = p; !q.empty() && q != q.parent_path(); q = q.parent_path())
        if (fs::exists(q, ec) && !fs::is_directory(q, ec)) return q;
    return {};
}

[[noreturn]] void cannot_create(const std::string& dir, const std::string& flag,
                                const std::string& reason) {
    const std::string who = flag.empty() ? dir : flag + " " + dir;
    const fs::path in_the_way = file_in_the_way(fs::path(dir));
    if (in_the_way == fs::path(dir))
        throw InputError(fmt::format("{}: is a file, not a folder", who));
    if (!in_the_way.empty())
        throw InputError(fmt::format("{}: cannot create the folder: {} is a file, not a folder",
                                     who, in_the_way.string()));
    throw InputError(fmt::format("{}: cannot create the folder: {}", who, reason));
}

std::string random_tag() {
    std::random_device rd;
    return fmt::format("{:08x}", rd());
}

// The folder's path without a trailing separator ("out/x/" -> "out/x"), so
// that its sibling is "out/x.tmp-..." and not "out/x/.tmp-...".
fs::path folder_path(const std::string& dir) {
    fs::path p = fs::absolute(fs::path(dir)).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();
    return p;
}

void check_replaceable(const std::string& dir) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(fmt::format("{}: exists and is not a folder", dir));
    for (const auto& e : fs::directory_iterator(dir, ec)) {
        const std::string name = e.path().filename().string();
        if (!result_entry(name) && !vtk_folder(e.path()))
            throw InputError(fmt::format(
                "{}: the folder holds '{}', which is not part of a demlab result; a result "
                "folder is replaced as a whole, so give a new or empty folder",
                dir, name));
    }
}

} // namespace

void clear_result_folder(const std::string& dir) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) return;
    check_replaceable(dir);
    std::vector<fs::path> old;
    for (const auto& e : fs::directory_iterator(dir, ec))
        old.push_back(e.path());
    for (const fs::path& p : old)
        fs::remove_all(p, ec);
}

void remove_temporaries(const std::string& dir) {
    std::error_code ec;
    std::vector<fs::path> stale;
    for (const fs::path& d : {fs::path(dir), fs::path(dir) / "particles"})
        for (const auto& e : fs::directory_iterator(d, ec))
            if (e.path().filename().string().find(".tmp.") != std::string::npos)
                stale.push_back(e.path());
    for (const fs::path& p : stale)
        fs::remove(p, ec);
}

void check_output_folder(const std::string& dir, const std::string& flag) {
    const fs::path in_the_way = file_in_the_way(fs::path(dir));
    if (!in_the_way.empty()) cannot_create(dir, flag, "");
}

void create_folder(const std::string& dir, const std::string& flag) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) cannot_create(dir, flag, ec.message());
    if (!fs::is_directory(dir, ec)) cannot_create(dir, flag, "exists and is not a folder");
}

StagedFolder::StagedFolder(std::string dir) : dir_(std::move(dir)) {
    const fs::path target = folder_path(dir_);
    const fs::path parent = target.parent_path();
    create_folder(parent.string(), "");
    for (int attempt = 0;; ++attempt) {
        const fs::path stage = parent / fmt::format("{}.tmp-{}-{}", target.filename().string(),
                                                    ::getpid(), random_tag());
        if (::mkdir(stage.c_str(), 0777) == 0) {
            stage_ = stage.string();
            return;
        }
        const int err = errno; // read before anything else can change it
        if (err != EEXIST || attempt == 8)
            throw InputError(fmt::format("{}: cannot create the staging folder {}: {}", dir_,
                                         stage.string(), std::strerror(err)));
    }
}

StagedFolder::~StagedFolder() {
    if (committed_) return;
    std::error_code ec;
    fs::remove_all(stage_, ec);
}

std::string StagedFolder::path(const std::string& name) const {
    return (fs::path(stage_) / name).string();
}

void StagedFolder::commit() {
    const std::string target = folder_path(dir_).string();
    for (int attempt = 0; attempt < 8; ++attempt) {
        // Absent (or an empty folder): one rename puts the result in place.
        if (::rename(stage_.c_str(), target.c_str()) == 0) {
            committed_ = true;
            return;
        }
        int err = errno;
        if (err == ENOTDIR) throw InputError(fmt::format("{}: exists and is not a folder", dir_));
        if (err != EEXIST && err != ENOTEMPTY)
            throw InputError(
                fmt::format("{}: cannot move the result into place: {}", dir_, std::strerror(err)));
        check_replaceable(dir_);
        // Swap both folders in one step: DIR is never missing or mixed.
        if (::renameat2(AT_FDCWD, stage_.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
            std::error_code ec;
            fs::remove_all(stage_, ec); // now the old result
            committed_ = true;
            return;
        }
        err = errno;
        if (err == ENOENT) continue; // DIR went away meanwhile: try the plain rename again
        if (err != EINVAL && err != ENOSYS)
            throw InputError(
                fmt::format("{}: cannot move the result into place: {}", dir_, std::strerror(err)));
        // A file system without RENAME_EXCHANGE: move the old folder aside first.
        const std::string aside = fmt::format("{}.old-{}-{}", target, ::getpid(), random_tag());
        if (::rename(target.c_str(), aside.c_str()) != 0) {
            err = errno;
            if (err == ENOENT) continue;
            throw InputError(
                fmt::format("{}: cannot move the old result aside: {}", dir_, std::strerror(err)));
        }
        std::error_code ec;
        if (::rename(stage_.c_str(), target.c_str()) == 0) {
            fs::remove_all(aside, ec);
            committed_ = true;
            return;
        }
        err = errno;
        fs::remove_all(aside, ec);
        if (err != EEXIST && err != ENOTEMPTY)
            throw InputError(
                fmt::format("{}: cannot move the result into place: {}", dir_, std::strerror(err)));
    }
    throw InputError(fmt::format("{}: cannot move the result into place: other processes keep "
                                 "replacing the folder",
                                 dir_));
}

FolderLock::FolderLock(const std::string& dir, const std::string& flag, const std::string& marker) {
    create_folder(dir, flag);
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) cannot_create(dir, flag, std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
        const int err = errno;
        if (err == EINTR) continue;
        ::close(fd_);
        fd_ = -1;
        throw InputError(
            fmt::format("{} {}: cannot lock the folder: {}", flag, dir, std::strerror(err)));
    }
    std::error_code ec;
    fs::remove(fs::path(dir) / marker, ec);
}

FolderLock::~FolderLock() {
    if (fd_ >= 0) ::close(fd_); // closing releases the lock
}

} // namespace demlab
