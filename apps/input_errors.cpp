#include "apps/input_errors.hpp"

#include "engine/csv.hpp"
#include "engine/frames.hpp"
#include "engine/input_limits.hpp"
#include "engine/output_lock.hpp"
#include "engine/plugin/plugin_error.hpp"
#include "engine/scene.hpp"
#include "models/model_file.hpp"

namespace decant::cli {

bool is_bad_input(const std::exception& e) {
  if (dynamic_cast<const SceneError*>(&e) || dynamic_cast<const CsvError*>(&e) ||
      dynamic_cast<const ModelFileError*>(&e) || dynamic_cast<const FrameError*>(&e) ||
      dynamic_cast<const InputFileError*>(&e) || dynamic_cast<const OutputFolderError*>(&e))
    return true;
  const auto* p = dynamic_cast<const plugin::PluginError*>(&e);
  return p && p->status() == DECANT_INVALID_ARGUMENT;
}

}  // namespace decant::cli
