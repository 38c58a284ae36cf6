// `decant ml`: placeholder until the learned models land.
#include <iostream>

#include "apps/cli.hpp"
#include "apps/commands.hpp"

namespace decant::cli {

int ml_command(int, char**) {
  std::cerr << "decant ml: not available in this build yet\n";
  return kExitFailure;
}

}  // namespace decant::cli
