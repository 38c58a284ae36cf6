// Command line: which exceptions are the user's bad input (exit 2) rather than an
// internal failure (exit 1): malformed or oversized scenes, CSVs, frames and model files,
// refused parameters, output folders that cannot be written or are in use.
#pragma once

#include <exception>

namespace decant::cli {

bool is_bad_input(const std::exception& e);

}  // namespace decant::cli
