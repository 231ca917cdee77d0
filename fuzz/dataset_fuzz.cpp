// The dataset reader (io::ReadDataset) on an HDF5 file image, then the rows check of fit.
// soty-modules: io
#include "fuzz_util.hpp"
#include "soty/io/dataset.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    const soty::io::Dataset ds = soty::io::ReadDatasetImage(bytes, "DATASET.h5");
    soty::io::RequireRows(ds, "DATASET.h5", 2);
  });
}
