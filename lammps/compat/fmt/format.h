// Compatibility shim for Debian 12's liblammps-dev (LAMMPS 29 Sep 2021).
//
// Its headers (utils.h, error.h, pointers.h) include "fmt/format.h" and
// call fmt::make_args_checked, expecting the fmt 7 that LAMMPS bundles
// (namespace fmt::v7_lmp, compiled into liblammps.so); the package does not
// ship those headers, so they find Debian's fmt 9, which removed
// make_args_checked, and do not compile. This file is found first (it is
// on the include path before /usr/include), includes the real fmt 9 and
// declares make_args_checked so that the headers compile. The formatting
// templates of LAMMPS (Error::all(file, line, format, args...),
// utils::logmesg(lmp, format, args...)) still must not be called from
// demlab's code: liblammps.so has them for fmt::v7_lmp only and the link
// would fail. demlab's LAMMPS code formats its messages itself and calls
// the std::string overloads.
#pragma once
#pragma GCC system_header // #include_next is a GCC extension (-Wpedantic)
#include_next <fmt/format.h>

namespace fmt {
template <typename... Args, typename S>
auto make_args_checked(const S&, const Args&... args) {
    return fmt::make_format_args(args...);
}
} // namespace fmt
