// Fuzz target: an experiment's models/manifest.json (parse_manifest), as `decant plan
// --models DIR` reads it. Model files it names stay inside the manifest's folder.
#include <filesystem>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "planners/model_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant::planning;
  Manifest manifest;
  try {
    manifest = parse_manifest(std::string(decant::fuzz::bytes(data, size)), "manifest.json");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const auto& [skill, entry] : manifest.skills) {
    FUZZ_CHECK(!entry.model.empty() && entry.d_max >= 0 && entry.beta >= 0);
    for (const std::filesystem::path file : {entry.model_file, entry.deviation_file}) {
      FUZZ_CHECK(!file.is_absolute());
      for (const std::filesystem::path& part : file) FUZZ_CHECK(part != "..");
    }
  }
  return 0;
}
