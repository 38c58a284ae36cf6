// Subcommands whose modules are still being built; each says so and exits 1.
#include <iostream>

#include "apps/cli.hpp"
#include "apps/commands.hpp"

namespace decant::cli {
namespace {
int not_yet(const char* name) {
  std::cerr << "decant " << name << ": not available in this build yet\n";
  return kExitFailure;
}
}  // namespace

int plugins_command(int, char**) { return not_yet("plugins"); }
int run_skill_command(int, char**) { return not_yet("run-skill"); }
int ml_command(int, char**) { return not_yet("ml"); }
int render_command(int, char**) { return not_yet("render"); }
int plan_command(int, char**) { return not_yet("plan"); }
int experiment_command(int, char**) { return not_yet("experiment"); }

}  // namespace decant::cli
