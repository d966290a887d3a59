// demlab: the command-line front end. Maps errors to exit statuses:
// 2 bad input (file, key or flag named) or output that cannot be written,
// 3 numerical failure.
#include "cli/commands.hpp"
#include "common/errors.hpp"
#include "demlab_version.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

namespace {

// The option `name` of the deepest subcommand parsed that has one.
const CLI::Option* find_option(const CLI::App* app, const std::string& name) {
    for (const CLI::App* sub : app->get_subcommands())
        if (const CLI::Option* o = find_option(sub, name)) return o;
    return app->get_option_no_throw(name);
}

// CLI11 reports a value of the wrong type as "Could not convert: --dt = abc";
// this says what was expected too ("--dt: expected a number, got "abc"").
std::string failure_message(const CLI::App* app, const CLI::Error& e) {
    const std::string what = e.what(), lead = "Could not convert: ";
    const std::size_t eq = what.find(" = ");
    if (e.get_name() != "ConversionError" || what.rfind(lead, 0) != 0 || eq == std::string::npos)
        return CLI::FailureMessage::simple(app, e);
    const std::string name = what.substr(lead.size(), eq - lead.size());
    const CLI::Option* opt = find_option(app, name);
    const std::string type = opt ? opt->get_type_name() : "";
    const char* expected = type.find("FLOAT") != std::string::npos  ? "a number"
                           : type.find("UINT") != std::string::npos ? "a whole number >= 0"
                           : type.find("INT") != std::string::npos  ? "an integer"
                                                                    : "a valid value";
    return fmt::format("{}: expected {}, got \"{}\"\nRun with --help for more information.\n", name,
                       expected, what.substr(eq + 3));
}

int run(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::Success& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return demlab::exit_input_error;
    } catch (const demlab::InputError& e) {
        fmt::print(stderr, "demlab: error: {}\n", e.what());
        return demlab::exit_input_error;
    } catch (const demlab::NumericalError& e) {
        fmt::print(stderr, "demlab: numerical failure: {}\n", e.what());
        return demlab::exit_numerical_error;
    } catch (const std::exception& e) {
        fmt::print(stderr, "demlab: internal error: {}\n", e.what());
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"demlab: the speed/accuracy trade of DEM contact integration, made visible"};
    app.failure_message(failure_message); // before the subcommands, which copy it
    app.set_version_flag("--version", std::string("demlab ") + demlab::version);
    app.require_subcommand(1);
    using namespace demlab::cli;
    add_scene_commands(app);
    add_reference_command(app);
    add_run_command(app);
    add_table_commands(app);
    add_study_commands(app);
    add_tradeoff_command(app);
    add_advise_command(app);
    add_demo_command(app);
    add_regress_commands(app);
    add_stability_command(app);
    add_lammps_commands(app);
    int status = run(app, argc, argv);
    // Output lost to a full disk or a closed pipe is a failure of the
    // environment, not of the numbers: exit 2, as for an unwritable -o.
    errno = 0;
    const bool flushed = std::fflush(stdout) == 0;
    const int err = errno;
    if (!flushed || std::ferror(stdout)) {
        fmt::print(stderr, "demlab: error: writing to standard output failed: {}\n",
                   err != 0 ? std::strerror(err) : "an earlier write failed");
        if (status == 0) status = demlab::exit_input_error;
    }
    return status;
}
