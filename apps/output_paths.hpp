// Command line: output paths checked before any work, so that an unwritable one is bad
// input (exit 2) in every command rather than a failure after minutes of work. Output
// folders are locked (engine/output_lock.hpp); output files need a writable folder.
#pragma once

#include <string>

#include "engine/output_lock.hpp"

namespace decant::cli {

// Throws OutputFolderError naming the option when the file's folder is missing or not
// writable, or the path is a folder.
void check_output_file(const std::string& path, const std::string& option);

}  // namespace decant::cli
