// Plugin host: trying a library's load in a child process first, so that a library that
// crashes, ends the process or hangs in its constructors or its registration is reported
// as a failed library instead of taking the host down with it.
#pragma once

#include <functional>
#include <string>

namespace decant::plugin {

// How long a probe may take before the library is refused as hanging, in seconds. A real
// registration takes milliseconds (the built-in ones under 20 ms).
inline constexpr double kProbeSeconds = 10;

// Runs `attempt` (a dlopen and registration) in a forked child and waits for it at most
// `timeout_seconds`. Returns "" when the child came back from it, otherwise why the
// library must not be loaded here: the signal it crashed with, the exit status it ended
// the process with, or that it did not finish in time (the child is then killed).
std::string probe_in_child(const std::function<void()>& attempt, double timeout_seconds = kProbeSeconds);

}  // namespace decant::plugin
