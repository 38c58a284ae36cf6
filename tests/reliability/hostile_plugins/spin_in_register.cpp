// A library whose registration never returns.
#include <chrono>
#include <thread>

#include "decant_plugin.hpp"

DECANT_PLUGIN(registrar) {
  (void)registrar;
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}
