// `decant plan` and `decant experiment`: placeholders until the planner lands.
#include <iostream>

#include "apps/cli.hpp"
#include "apps/commands.hpp"

namespace decant::cli {

int plan_command(int, char**) {
  std::cerr << "decant plan: not available in this build yet\n";
  return kExitFailure;
}

int experiment_command(int, char**) {
  std::cerr << "decant experiment: not available in this build yet\n";
  return kExitFailure;
}

}  // namespace decant::cli
