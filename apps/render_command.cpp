// `decant render`: placeholder until the renderer lands.
#include <iostream>

#include "apps/cli.hpp"
#include "apps/commands.hpp"

namespace decant::cli {

int render_command(int, char**) {
  std::cerr << "decant render: not available in this build yet\n";
  return kExitFailure;
}

}  // namespace decant::cli
