// Fuzzing: model files with their length field and checksum made consistent, so that a
// mutation reaches the payload reader instead of failing the checksum every time. The
// header checks are still exercised: magic, version and kind come from the input.
#pragma once

#include <cstring>
#include <string>
#include <string_view>

#include "models/model_file.hpp"

namespace decant::fuzz {

inline std::string sealed_model_file(std::string_view input) {
  std::string file(input);
  if (file.size() < kModelFileHeaderSize + kModelFileChecksumSize) return file;
  const std::uint64_t length = file.size() - kModelFileHeaderSize - kModelFileChecksumSize;
  std::memcpy(file.data() + 16, &length, 8);  // little-endian hosts only (as the model files)
  const std::uint64_t checksum = fnv1a64(std::string_view(file).substr(0, file.size() - kModelFileChecksumSize));
  std::memcpy(file.data() + file.size() - kModelFileChecksumSize, &checksum, 8);
  return file;
}

}  // namespace decant::fuzz
