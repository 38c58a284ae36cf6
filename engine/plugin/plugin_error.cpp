#include "engine/plugin/plugin_error.hpp"

#include <iostream>

namespace decant::plugin::detail {

void throw_callback_failure(const std::string& library, const std::string& subject, const char* callback,
                            decant_status status, const char* message) {
  const std::string why = message && *message ? message : "(no message)";
  throw PluginError(library, status == DECANT_INVALID_ARGUMENT ? DECANT_INVALID_ARGUMENT : DECANT_ERROR,
                    "plugin " + library + ": " + subject + ": " + callback + " failed: " + why);
}

std::string destroy_failure(const std::string& library, const std::string& subject, const char* callback,
                            const std::exception_ptr& thrown) {
  std::string why = "threw an exception across the C ABI";
  try {
    std::rethrow_exception(thrown);
  } catch (const std::exception& e) {
    why = std::string("threw a C++ exception across the C ABI: ") + e.what();
  } catch (...) {
  }
  return "plugin " + library + ": " + subject + ": " + callback + " failed: " + why;
}

void report_destroy_failure(const std::string& message) noexcept {
  try {
    std::cerr << "decant: warning: " << message << " (the object is dropped; the plugin may have leaked it)\n";
  } catch (...) {
  }
}

}  // namespace decant::plugin::detail
