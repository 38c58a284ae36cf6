// Learned models: a fitted random forest or Gaussian process bound to the names of the
// CSV columns it reads and predicts, saved as one model file (what `decant ml` uses).
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "models/gaussian_process.hpp"
#include "models/random_forest.hpp"

namespace decant {

class ColumnModel {
 public:
  using Regressor = std::variant<RandomForestRegressor, GaussianProcessRegressor>;

  // The regressor must be fitted, with as many inputs and outputs as names.
  ColumnModel(std::vector<std::string> input_names, std::vector<std::string> output_names, Regressor regressor);
  // Fits `regressor` on `inputs` -> `outputs`, the named columns of the data file `source`
  // (one row per data row). A value it cannot be fitted on (training_values.hpp) is an
  // std::invalid_argument naming the file, the column and the data row.
  static ColumnModel fit(std::vector<std::string> input_names, std::vector<std::string> output_names,
                         Regressor regressor, const RowMatrix& inputs, const RowMatrix& outputs,
                         const std::string& source);

  const std::vector<std::string>& input_names() const { return input_names_; }
  const std::vector<std::string>& output_names() const { return output_names_; }
  const Regressor& regressor() const { return regressor_; }
  bool is_gaussian_process() const { return std::holds_alternative<GaussianProcessRegressor>(regressor_); }

  // Columns: the outputs, and for a Gaussian process "<output>_std" after them.
  std::vector<std::string> prediction_columns() const;
  RowMatrix predict(const RowMatrix& inputs, PredictiveStd std_kind) const;
  // One paragraph: the kind, the columns and the fitted model's settings.
  std::string describe() const;

  void save(const std::string& path) const;
  static ColumnModel load(const std::string& path);

 private:
  std::vector<std::string> input_names_, output_names_;
  Regressor regressor_;
};

}  // namespace decant
