// Command line: which exceptions are the user's bad input (exit 2) rather than an
// internal failure (exit 1): malformed scenes, CSVs and model files, refused parameters.
#pragma once

#include <exception>

namespace decant::cli {

bool is_bad_input(const std::exception& e);

}  // namespace decant::cli
