// `decant plugins` and `decant run-skill`: placeholders until the plugin host lands.
#include <iostream>

#include "apps/cli.hpp"
#include "apps/commands.hpp"

namespace decant::cli {

int plugins_command(int, char**) {
  std::cerr << "decant plugins: not available in this build yet\n";
  return kExitFailure;
}

int run_skill_command(int, char**) {
  std::cerr << "decant run-skill: not available in this build yet\n";
  return kExitFailure;
}

}  // namespace decant::cli
