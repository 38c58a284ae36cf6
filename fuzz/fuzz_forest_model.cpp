// Fuzz target: the random-forest model-file loader (header, then RandomForestRegressor::read).
// A forest it loads must answer every finite query with finite values, ending in a leaf.
#include <cmath>
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/sealed_model.hpp"
#include "models/random_forest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  try {
    const ModelFileContents file = parse_model_file(fuzz::sealed_model_file(fuzz::bytes(data, size)), "fuzz.model");
    if (file.kind != ModelFileKind::RandomForest) return 0;
    ByteReader in(file.payload, "fuzz.model");
    const RandomForestRegressor forest = RandomForestRegressor::read(in);
    in.expect_end();
    FUZZ_CHECK(forest.fitted() && forest.inputs() >= 1 && forest.outputs() >= 1);
    if (forest.inputs() > (1 << 16) || forest.outputs() > (1 << 16)) return 0;  // queries of the harness's size only
    std::vector<double> x(static_cast<std::size_t>(forest.inputs())), y(static_cast<std::size_t>(forest.outputs()));
    for (const double v : {0.0, 1e300, -1e300}) {
      std::fill(x.begin(), x.end(), v);
      forest.predict_one(x.data(), y.data());
      for (const double out : y) FUZZ_CHECK(std::isfinite(out));
    }
  } catch (const ModelFileError&) {
  }
  return 0;
}
