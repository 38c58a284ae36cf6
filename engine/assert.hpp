// Engine: DECANT_ASSERT(condition, message) checks an invariant of the code (never of the
// input: bad input is an error with a message). On in Debug, RelWithDebInfo and sanitizer
// builds (DECANT_ENABLE_ASSERTS), compiled out in Release; a failure prints the condition,
// the message and the source location, then aborts.
#pragma once

#if defined(DECANT_ENABLE_ASSERTS)
#include <cstdio>
#include <cstdlib>

namespace decant::detail {
[[noreturn]] inline void assertion_failed(const char* condition, const char* message, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: internal error: assertion '%s' failed: %s\n", file, line, condition, message);
  std::abort();
}
}  // namespace decant::detail

#define DECANT_ASSERT(condition, message) \
  ((condition) ? static_cast<void>(0) : ::decant::detail::assertion_failed(#condition, message, __FILE__, __LINE__))
#else
#define DECANT_ASSERT(condition, message) static_cast<void>(sizeof(static_cast<bool>(condition)))
#endif
