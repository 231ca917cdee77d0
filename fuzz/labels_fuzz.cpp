// The labels reader (io::ReadLabels) on an HDF5 file image, then the per-frame expansion.
// soty-modules: io
#include <vector>

#include "fuzz_util.hpp"
#include "soty/io/labels.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    const soty::io::LabelSet labels = soty::io::ReadLabelsImage(bytes, "GAME.labels.h5");
    if (labels.log_num_frames > (1 << 20)) return;  // a valid file may name a long log
    std::vector<soty::LabelClass> cls;
    std::vector<bool> labelled;
    soty::io::LabelsPerFrame(labels, labels.log_num_frames, &cls, &labelled);
  });
}
