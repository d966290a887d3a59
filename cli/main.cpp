// demlab: the command-line front end. Maps errors to exit statuses:
// 2 bad input (file, key or flag named), 3 numerical failure.
#include "cli/commands.hpp"
#include "common/errors.hpp"
#include "demlab_version.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
    CLI::App app{"demlab: the speed/accuracy trade of DEM contact integration, made visible"};
    app.set_version_flag("--version", std::string("demlab ") + demlab::version);
    app.require_subcommand(1);
    using namespace demlab::cli;
    add_scene_commands(app);
    add_reference_command(app);
    add_run_command(app);
    add_table_commands(app);
    add_study_commands(app);
    add_tradeoff_command(app);
    add_demo_command(app);
    add_regress_commands(app);
    add_stability_command(app);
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
