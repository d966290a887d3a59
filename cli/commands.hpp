// Each command group registers itself on the CLI11 app from its own file.
#pragma once
namespace CLI {
class App;
}

namespace demlab::cli {
void add_scene_commands(CLI::App& app);    // scene check, laws
void add_reference_command(CLI::App& app); // reference
void add_run_command(CLI::App& app);       // run
void add_table_commands(CLI::App& app);    // table build|show
void add_study_commands(CLI::App& app);    // study danby|zhang-whiten
void add_tradeoff_command(CLI::App& app);  // tradeoff
void add_advise_command(CLI::App& app);    // advise
void add_demo_command(CLI::App& app);      // demo
void add_regress_commands(CLI::App& app);  // regress record|check
void add_stability_command(CLI::App& app); // stability
void add_lammps_commands(CLI::App& app);   // export lammps, import lammps
} // namespace demlab::cli
