// Engine: writing files so that nothing half-written is ever left behind: the content
// goes to a temporary file beside the target, which is then renamed into place.
#pragma once

#include <string>

namespace decant {

// Throws std::runtime_error naming the path when the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace decant
