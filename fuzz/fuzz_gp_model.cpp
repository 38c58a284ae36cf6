// Fuzz target: the Gaussian-process model-file loader (header, then
// GaussianProcessRegressor::read), and a prediction with what it loaded.
#include <vector>

#include "fuzz/fuzz_support.hpp"
#include "fuzz/sealed_model.hpp"
#include "models/gaussian_process.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  try {
    const ModelFileContents file = parse_model_file(fuzz::sealed_model_file(fuzz::bytes(data, size)), "fuzz.model");
    if (file.kind != ModelFileKind::GaussianProcess) return 0;
    ByteReader in(file.payload, "fuzz.model");
    const GaussianProcessRegressor gp = GaussianProcessRegressor::read(in);
    in.expect_end();
    FUZZ_CHECK(gp.fitted() && gp.inputs() >= 1 && gp.outputs() >= 1);
    std::vector<double> x(static_cast<std::size_t>(gp.inputs()), 0.5), mean(static_cast<std::size_t>(gp.outputs())),
        std(mean.size());
    for (const PredictiveStd kind : {PredictiveStd::Latent, PredictiveStd::WithNoise}) {
      gp.predict_one(x.data(), mean.data(), std.data(), kind);
      for (const double s : std) FUZZ_CHECK(!(s < 0));
    }
  } catch (const ModelFileError&) {
  }
  return 0;
}
