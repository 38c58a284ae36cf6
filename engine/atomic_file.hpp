// Engine: writing files so that nothing half-written is ever left behind (the SDK's
// implementation: a temporary file beside the target, synced, then renamed into place).
#pragma once

#include "engine/plugin/decant_files.hpp"

namespace decant {

// Throws std::runtime_error naming the path when the file cannot be written.
using sdk::write_file_atomically;

}  // namespace decant
