// Broken plugin for the handshake tests: built for an ABI version the host does not speak.
#include "decant_plugin.h"

extern "C" DECANT_PLUGIN_EXPORT uint32_t decant_plugin_abi_version(void) { return 0; }
extern "C" DECANT_PLUGIN_EXPORT decant_status decant_plugin_register(const decant_registrar*, decant_error*) {
  return DECANT_OK;
}
