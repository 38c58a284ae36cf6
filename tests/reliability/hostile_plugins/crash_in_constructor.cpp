// A library that crashes (SIGSEGV) in a static constructor, before any entry point runs.
#include <csignal>

#include "decant_plugin.hpp"

namespace {
[[gnu::constructor]] void crash_on_load() { std::raise(SIGSEGV); }
}  // namespace

DECANT_PLUGIN(registrar) { (void)registrar; }
