// Decant plugin SDK (C++ side): helpers that keep exceptions from crossing the C ABI of
// decant_plugin.h. Header-only; plugin authors include this instead of the C header.
#pragma once

#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "decant_plugin.h"

namespace decant::sdk {

// Thrown inside a callback to report DECANT_INVALID_ARGUMENT (bad parameters, file, data).
class InvalidArgument : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline void set_error(decant_error* error, const char* message) noexcept {
  if (!error) return;
  std::snprintf(error->message, sizeof error->message, "%s", message ? message : "");
}

// Runs f, turning any exception into a status and a message: the body of every callback.
template <class F>
decant_status guarded(decant_error* error, F&& f) noexcept {
  try {
    f();
    return DECANT_OK;
  } catch (const InvalidArgument& e) {
    set_error(error, e.what());
    return DECANT_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    set_error(error, "out of memory");
    return DECANT_ERROR;
  } catch (const std::exception& e) {
    set_error(error, e.what());
    return DECANT_ERROR;
  } catch (...) {
    set_error(error, "unknown exception");
    return DECANT_ERROR;
  }
}

}  // namespace decant::sdk
