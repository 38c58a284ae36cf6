// Engine: the two ways the code reports its own bugs, never the user's input (bad input
// is a std::invalid_argument or a file's own error type naming the file and field; the
// commands exit 2 on it):
// - DECANT_ASSERT(condition, message) checks an invariant on hot paths. On in Debug,
//   RelWithDebInfo and sanitizer builds (DECANT_ENABLE_ASSERTS), compiled out in Release;
//   a failure prints the condition, the message and the source location, then aborts.
// - InternalError is thrown where a caller broke an interface's contract (a model asked
//   for what its kind has not, rows of the wrong width): always on; the commands exit 1.
#pragma once

#include <stdexcept>
#include <string>

namespace decant {

// Not a std::invalid_argument, so that no handler mistakes it for bad input.
class InternalError : public std::logic_error {
 public:
  explicit InternalError(const std::string& what) : std::logic_error("internal error: " + what) {}
};

}  // namespace decant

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
