// Values the models are fitted on and queried with: data beyond what a fit's arithmetic
// holds are refused naming their place; data within it give models their own loaders
// accept and finite predictions; any finite query is answered finitely.
#include <cfloat>

#include "models/column_model.hpp"
#include "models/gaussian_process.hpp"
#include "models/random_forest.hpp"
#include "models/training_values.hpp"
#include "tests/models/model_test_support.hpp"

namespace decant {
namespace {

using test::DataSet;

// The TrainingValueError that fitting throws (or a failure when nothing is thrown).
template <class Model>
TrainingValueError fit_error(Model model, const RowMatrix& x, const RowMatrix& y) {
  try {
    model.fit(x, y);
  } catch (const TrainingValueError& e) {
    return e;
  }
  ADD_FAILURE() << "the fit accepted the data";
  return TrainingValueError("none", false, -1, -1, "");
}

GaussianProcessRegressor quick_gp() {
  GaussianProcessOptions o;
  o.restarts = 0;
  return GaussianProcessRegressor(o);
}

RandomForestRegressor small_forest() {
  RandomForestOptions o;
  o.trees = 10;
  return RandomForestRegressor(o);
}

// The reproducer of `ml fit` on values near 1e300: as single-precision floats the inputs
// became infinite and a threshold between two of them NaN, which the loader refused.
TEST(TrainingValues, TheForestRefusesInputsBeyondSinglePrecisionNamingRowAndColumn) {
  DataSet d = test::smooth_two_output_data(40, 51, 0.1);
  d.inputs(7, 2) = 1e300;
  const TrainingValueError e = fit_error(small_forest(), d.inputs, d.outputs);
  EXPECT_FALSE(e.in_outputs());
  EXPECT_EQ(e.row(), 7);
  EXPECT_EQ(e.column(), 2);
  EXPECT_NE(e.reason().find("1e+300"), std::string::npos) << e.reason();
  EXPECT_NE(e.reason().find("single precision"), std::string::npos) << e.reason();
  d.inputs(7, 2) = -3.5e38;  // just beyond FLT_MAX = 3.40282e38
  EXPECT_EQ(fit_error(small_forest(), d.inputs, d.outputs).column(), 2);
}

TEST(TrainingValues, BothModelsRefuseValuesBeyondTheLimitAndNonFiniteOnes) {
  DataSet d = test::single_output(test::smooth_two_output_data(40, 52, 0.1), 0);
  d.outputs(3, 0) = -2 * kLargestTrainingValue;
  for (const TrainingValueError& e :
       {fit_error(small_forest(), d.inputs, d.outputs), fit_error(quick_gp(), d.inputs, d.outputs)}) {
    EXPECT_TRUE(e.in_outputs());
    EXPECT_EQ(e.row(), 3);
    EXPECT_EQ(e.column(), 0);
    EXPECT_NE(e.reason().find("larger in magnitude than 1e+100"), std::string::npos) << e.reason();
  }
  d = test::single_output(test::smooth_two_output_data(40, 52, 0.1), 0);
  d.inputs(5, 1) = 1e101;  // fine for nothing: the GP's standardisation squares it
  EXPECT_EQ(fit_error(quick_gp(), d.inputs, d.outputs).row(), 5);
  d.inputs(5, 1) = std::numeric_limits<double>::quiet_NaN();
  const TrainingValueError nan = fit_error(small_forest(), d.inputs, d.outputs);
  EXPECT_NE(nan.reason().find("not a finite number"), std::string::npos) << nan.reason();
  EXPECT_NE(std::string(nan.what()).find("input column 1, row 5"), std::string::npos) << nan.what();
}

// Values at the limits, tiny values, constant and duplicated columns, a single row: each
// fitted model's file loads again and predicts what the fitted model did, finitely.
TEST(TrainingValues, EveryModelFittedOnValuesWithinTheLimitsLoadsAgain) {
  const test::TemporaryDirectory dir;
  const DataSet base = test::single_output(test::smooth_two_output_data(30, 53, 0.1), 0);
  std::vector<std::pair<std::string, DataSet>> cases;
  const auto scaled = [&](double largest_input, double largest_output) {  // largest magnitudes
    DataSet d = base;
    d.inputs *= largest_input / d.inputs.cwiseAbs().maxCoeff();
    d.outputs *= largest_output / d.outputs.cwiseAbs().maxCoeff();
    return d;
  };
  cases.push_back({"outputs at the limit", scaled(1.0, kLargestTrainingValue)});
  cases.push_back({"inputs at single precision's limit", scaled(kLargestForestInput, 1.0)});
  cases.push_back({"tiny values", scaled(1e-300, 1e-300)});
  DataSet constant = base;
  constant.inputs.col(1).setConstant(4.0);
  constant.outputs.setConstant(-2.0);
  cases.push_back({"constant columns and outputs", constant});
  DataSet duplicated = base;
  duplicated.inputs.bottomRows(15) = duplicated.inputs.topRows(15);
  cases.push_back({"duplicated rows", duplicated});
  cases.push_back({"one row", test::first_rows(base, 1)});

  for (const auto& [name, d] : cases) {
    SCOPED_TRACE(name);
    const std::string path = dir.file("model");
    std::vector<ColumnModel::Regressor> regressors{small_forest()};
    if (d.inputs.cwiseAbs().maxCoeff() <= kLargestTrainingValue) regressors.push_back(quick_gp());
    for (ColumnModel::Regressor& regressor : regressors) {
      const ColumnModel fitted =
          ColumnModel::fit(d.input_names, d.output_names, std::move(regressor), d.inputs, d.outputs, "data.csv");
      fitted.save(path);
      const ColumnModel loaded = ColumnModel::load(path);
      const RowMatrix expected = fitted.predict(base.inputs, PredictiveStd::WithNoise);
      EXPECT_TRUE(expected.allFinite()) << (fitted.is_gaussian_process() ? "GP" : "forest");
      EXPECT_TRUE(test::same_bits(loaded.predict(base.inputs, PredictiveStd::WithNoise), expected));
    }
  }
}

// Far from the data the GP answers with its prior: correlation 0, however far (the
// reproducer: a query at 1e300 made the Matern term inf * 0 and the prediction NaN).
TEST(TrainingValues, AGaussianProcessQueriedFarAwayPredictsItsPrior) {
  const DataSet d = test::single_output(test::smooth_two_output_data(60, 54, 0.1), 0);
  GaussianProcessRegressor gp = quick_gp();
  gp.fit(d.inputs, d.outputs);
  const double y_mean = d.outputs.mean();
  const double y_std = std::sqrt((d.outputs.array() - y_mean).square().mean());
  RowMatrix far(3, 3);
  far << 1e300, 0, 0, -1e300, 1e300, 0.5, DBL_MAX, -DBL_MAX, DBL_MAX;
  RowMatrix mean, noisy, latent;
  gp.predict(far, mean, &noisy, PredictiveStd::WithNoise);
  gp.predict(far, mean, &latent, PredictiveStd::Latent);
  const MaternKernel& k = gp.kernel();
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(mean(r, 0), y_mean, 1e-12) << r;
    EXPECT_NEAR(noisy(r, 0), std::sqrt(k.signal_variance + k.noise_level) * y_std, 1e-12) << r;
    EXPECT_NEAR(latent(r, 0), std::sqrt(k.signal_variance) * y_std, 1e-12) << r;
    double one_mean = 0, one_std = 0;
    gp.predict_one(&far(r, 0), &one_mean, &one_std, PredictiveStd::WithNoise);
    EXPECT_EQ(one_mean, mean(r, 0));
    EXPECT_NEAR(one_std, noisy(r, 0), 1e-12);
  }
  Eigen::ArrayXd correlation;
  matern_correlations(2.5, Eigen::ArrayXd::Constant(2, std::numeric_limits<double>::infinity()), correlation);
  EXPECT_EQ(correlation(0), 0.0);
  matern_correlations(2.5, Eigen::ArrayXd::Constant(1, 2.0), correlation);  // the cap leaves finite ones alone
  EXPECT_DOUBLE_EQ(correlation(0), (1 + std::sqrt(5.0) * 2 + 5.0 * 4 / 3) * std::exp(-std::sqrt(5.0) * 2));
}

// A forest query beyond single precision lies beyond every threshold: the leaves of the
// largest (or smallest) training values answer it.
TEST(TrainingValues, AForestQueriedBeyondSinglePrecisionAnswersLikeItsMostExtremeInputs) {
  const DataSet d = test::single_output(test::smooth_two_output_data(60, 55, 0.1), 0);
  RandomForestRegressor forest = small_forest();
  forest.fit(d.inputs, d.outputs);
  RowMatrix far(2, 3), edge(2, 3);
  far << 1e300, 1e300, 1e300, -1e300, -1e300, -1e300;
  edge << 1.5, 1.5, 1.5, -1.5, -1.5, -1.5;  // beyond the training inputs in [-1, 1]
  EXPECT_TRUE(test::same_bits(forest.predict(far), forest.predict(edge)));
}

// Options a model file could not hold are refused before any work.
TEST(TrainingValues, OptionsBeyondWhatAModelFileHoldsAreRefused) {
  RandomForestOptions forest;
  forest.max_depth = (1 << 30) + 1;
  EXPECT_THROW(RandomForestRegressor{forest}, std::invalid_argument);
  GaussianProcessOptions gp;
  gp.restarts = (1 << 20) + 1;
  EXPECT_THROW(GaussianProcessRegressor{gp}, std::invalid_argument);
  const DataSet d = test::single_output(test::smooth_two_output_data(10, 56, 0.1), 0);
  const std::string long_name(5000, 'a');
  try {
    ColumnModel::fit({long_name, "b", "c"}, {"y"}, small_forest(), d.inputs, d.outputs, "data.csv");
    ADD_FAILURE() << "a 5000-byte column name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5000 bytes"), std::string::npos) << e.what();
  }
}

// A column model names the file, the column and the data row (counted from 1).
TEST(TrainingValues, AColumnModelNamesTheFileColumnAndRow) {
  DataSet d = test::smooth_two_output_data(20, 57, 0.1);
  d.outputs(11, 1) = 1e300;
  try {
    ColumnModel::fit(d.input_names, d.output_names, quick_gp(), d.inputs, d.outputs, "train.csv");
    ADD_FAILURE() << "1e300 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("train.csv: column 'y2', data row 12: 1e+300 is larger", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace decant
