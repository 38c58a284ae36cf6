// Learned-model plugins: what the random-forest and Gaussian-process plugins share:
// strict JSON options, transitions as matrices, and errors mapped to the plugin ABI.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <string>

#include "decant_plugin.hpp"
#include "models/matern_kernel.hpp"
#include "models/model_file.hpp"
#include "models/standardizer.hpp"
#include "models/training_values.hpp"

namespace decant::learned_plugin {

// The model options of `create`: a JSON object whose keys must all be known. Getters
// throw sdk::InvalidArgument naming the model and the option.
class Options {
 public:
  Options(const std::string& model, const std::string& json, const std::set<std::string>& known);
  int integer(const std::string& key, int fallback, int min) const;
  // As above, and at most `max` (a count that sizes work, e.g. trees).
  int integer(const std::string& key, int fallback, int min, int max) const;
  double number(const std::string& key, double fallback, double min) const;
  bool boolean(const std::string& key, bool fallback) const;
  // [lower, upper] in natural units, or "fixed".
  HyperparameterBounds bounds(const std::string& key) const;

 private:
  [[noreturn]] void bad(const std::string& key, const std::string& what) const;
  std::string model_;
  nlohmann::json json_;
};

// Rows of (s, params): the 5 state values then the skill's parameters.
RowMatrix state_action_rows(std::uint32_t n, const decant_state* s, const double* params, std::uint32_t num_params);
RowMatrix state_rows(std::uint32_t n, const decant_state* s);
// Checks a dataset handed to fit() against the instance; `needs_targets` for deviation estimators.
void check_dataset(const decant_dataset& data, std::uint32_t num_params, bool needs_targets, const std::string& model);
void check_batch(std::uint32_t n, const decant_state* s, const double* params, std::uint32_t num_params,
                 const void* out, const std::string& model);

// "transition 4, s.theta" (counted from 0) for a training value of (s, params) -> outputs,
// the outputs being s_next (an effect model) or the target (a deviation estimator).
std::string training_value_place(const TrainingValueError& e, bool outputs_are_states);

// Runs f; bad data, options and model files become sdk::InvalidArgument (DECANT_INVALID_ARGUMENT),
// a training value the model cannot use named by its transition and field.
template <class F>
void reporting_bad_input(F&& f, const std::string& model = "", bool outputs_are_states = false) {
  try {
    f();
  } catch (const TrainingValueError& e) {
    throw sdk::InvalidArgument(model + ": " + training_value_place(e, outputs_are_states) + ": " + e.reason());
  } catch (const std::invalid_argument& e) {
    throw sdk::InvalidArgument(e.what());
  } catch (const ModelFileError& e) {
    throw sdk::InvalidArgument(e.what());
  }
}

// The skill and parameter count an instance serves, stored in its model file and checked on load.
struct ServedSkill {
  // Throws sdk::InvalidArgument for a skill name longer than a model file holds.
  ServedSkill(std::string skill, std::uint32_t num_params);
  std::string skill;
  std::uint32_t num_params = 0;

  void write(ByteWriter& out) const;
  void check_matches(ByteReader& in) const;  // reads the stored one, throws if it differs
};

}  // namespace decant::learned_plugin
