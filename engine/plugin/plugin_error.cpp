#include "engine/plugin/plugin_error.hpp"

namespace decant::plugin::detail {

void throw_callback_failure(const std::string& library, const std::string& subject, const char* callback,
                            decant_status status, const char* message) {
  const std::string why = message && *message ? message : "(no message)";
  throw PluginError(library, status == DECANT_INVALID_ARGUMENT ? DECANT_INVALID_ARGUMENT : DECANT_ERROR,
                    "plugin " + library + ": " + subject + ": " + callback + " failed: " + why);
}

}  // namespace decant::plugin::detail
