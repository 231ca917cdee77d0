// The model reader (io::ReadModel) on an HDF5 file image; a model that reads must predict.
// soty-modules: io rules
#include <vector>

#include "fuzz_util.hpp"
#include "soty/io/model_file.hpp"
#include "soty/rules/outputs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    const soty::nn::Model model = soty::io::ReadModelImage(bytes, "MODEL.h5");
    std::vector<double> in(static_cast<std::size_t>(model.net.num_inputs()), 0.5);
    std::vector<double> out(static_cast<std::size_t>(model.net.num_outputs()));
    model.Predict(in, out);
    (void)model.Decide(in);
    soty::rules::CheckInterventionModel(model, "MODEL.h5");
  });
}
