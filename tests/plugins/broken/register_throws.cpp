// Broken plugin for the handshake tests: its registration entry point throws (the SDK's
// macro turns that into a failed status with the message).
#include <stdexcept>

#include "decant_plugin.hpp"

DECANT_PLUGIN(registrar) {
  (void)registrar;
  throw std::runtime_error("registration exploded on purpose");
}
