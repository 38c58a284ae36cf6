// Plugin host: the exception a failed plugin callback becomes (naming the library, the
// skill or model, and the callback, with the plugin's own message) and the call guard.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

#include "engine/plugin/decant_plugin.h"

namespace decant::plugin {

class PluginError : public std::runtime_error {
 public:
  PluginError(std::string library, decant_status status, const std::string& message)
      : std::runtime_error(message), library_(std::move(library)), status_(status) {}
  const std::string& library() const { return library_; }
  // DECANT_INVALID_ARGUMENT when the plugin blamed its input (parameters, file, data).
  decant_status status() const { return status_; }

 private:
  std::string library_;
  decant_status status_;
};

namespace detail {

[[noreturn]] void throw_callback_failure(const std::string& library, const std::string& subject, const char* callback,
                                         decant_status status, const char* message);

// Calls one plugin callback `call(decant_error*) -> decant_status`. A failure, or an
// exception that escaped the callback against the ABI's rules, becomes a PluginError.
template <class Call>
void call_plugin(const std::string& library, const std::string& subject, const char* callback, Call&& call) {
  decant_error error{};
  decant_status status = DECANT_ERROR;
  try {
    status = call(&error);
  } catch (const std::exception& e) {
    throw_callback_failure(library, subject, callback, DECANT_ERROR,
                           (std::string("threw a C++ exception across the C ABI: ") + e.what()).c_str());
  } catch (...) {
    throw_callback_failure(library, subject, callback, DECANT_ERROR, "threw an exception across the C ABI");
  }
  error.message[sizeof error.message - 1] = '\0';  // a plugin may have filled it to the end
  if (status != DECANT_OK) throw_callback_failure(library, subject, callback, status, error.message);
}

// The message of a destroy callback that threw (destroy has no status to return), as
// call_plugin words it: "plugin L: subject: callback failed: threw ...".
std::string destroy_failure(const std::string& library, const std::string& subject, const char* callback,
                            const std::exception_ptr& thrown);

void report_destroy_failure(const std::string& message) noexcept;

// Calls a destroy callback where nothing may be thrown (a destructor): an exception that
// escapes it is reported on stderr with the message above and the host goes on, since
// the object is gone either way (the plugin may have leaked what it held).
template <class Call>
void destroy_quietly(const std::string& library, const std::string& subject, const char* callback,
                     Call&& call) noexcept {
  try {
    call();
  } catch (...) {
    report_destroy_failure(destroy_failure(library, subject, callback, std::current_exception()));
  }
}
}  // namespace detail
}  // namespace decant::plugin
