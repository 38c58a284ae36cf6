// Broken plugin for the handshake tests: a shared library without Decant's entry points.
#include "decant_plugin.h"

extern "C" DECANT_PLUGIN_EXPORT int not_a_decant_plugin(void) { return 42; }
