// The one `decant` command line: dispatches to a subcommand (apps/commands.hpp).
#include <cstring>
#include <iostream>
#include <string>

#include "apps/cli.hpp"
#include "apps/commands.hpp"
#include "engine/provenance.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Command kCommands[] = {
    {"simulate", decant::cli::simulate_command, "step a scene, print the water accounting, export frames"},
    {"plugins", decant::cli::plugins_command, "list the skills and effect models found as plugins"},
    {"run-skill", decant::cli::run_skill_command, "run one skill closed-loop from a scene's initial state"},
    {"ml", decant::cli::ml_command, "fit and apply random forests and Gaussian processes on CSV data"},
    {"render", decant::cli::render_command, "render a rollout or exported frames off-screen (PNG, filmstrip, GIF)"},
    {"plan", decant::cli::plan_command, "plan one goal with model preconditions, execute it, print the outcome"},
    {"experiment", decant::cli::experiment_command, "run the paper's data collection and evaluation end to end"},
    {"study", decant::cli::study_command, "run the experiment for many seeds and pool them with 95% intervals"},
    {"trade-off", decant::cli::trade_off_command, "re-plan a study's test goals over a grid of beta and d_max"},
};

void print_help() {
  std::cout << "usage: decant <command> [arguments] [--help]\n\n"
               "Decant plans liquid manipulation with learned model preconditions on a\n"
               "CPU-only Position-Based-Fluids engine.\n\ncommands:\n";
  for (const Command& c : kCommands) {
    const std::string name = c.name;
    std::cout << "  " << name << std::string(14 - name.size(), ' ') << c.summary << "\n";
  }
  std::cout << "\n'decant <command> --help' describes a command; 'decant --version' the build.\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") || !std::strcmp(argv[1], "help")) {
    print_help();
    return argc < 2 ? decant::cli::kExitBadInput : decant::cli::kExitOk;
  }
  if (!std::strcmp(argv[1], "--version")) {  // the build, for bug reports and provenance.json
    std::cout << decant::version_text();
    return decant::cli::kExitOk;
  }
  decant::record_command_line(argc, argv);
  for (const Command& c : kCommands)
    if (argv[1] == std::string(c.name)) return c.run(argc - 2, argv + 2);
  std::cerr << "decant: unknown command '" << argv[1] << "' (see 'decant --help')\n";
  return decant::cli::kExitBadInput;
}
