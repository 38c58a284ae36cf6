// Decant plugin SDK (files): writing a file so that nothing half-written is ever left
// (engine/atomic_file.hpp, installed with the SDK).
#pragma once

#include "engine/atomic_file.hpp"

namespace decant::sdk {

// Throws std::runtime_error naming the path when the file cannot be written; the target
// then keeps its old content (or stays absent).
using decant::write_file_atomically;

}  // namespace decant::sdk
