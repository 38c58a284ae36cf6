// A library whose registration ends the process with exit status 0.
#include <cstdlib>

#include "decant_plugin.hpp"

DECANT_PLUGIN(registrar) {
  (void)registrar;
  std::exit(0);
}
