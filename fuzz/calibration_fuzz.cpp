// The calibration YAML reader (vision::ReadCalibrationText, what vision::ReadCalibration does
// after opening the file) on any text: refusals are DataErrors naming a field or a line.
// soty-modules: vision
#include <string_view>

#include "fuzz_util.hpp"
#include "soty/vision/calibration.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return soty::fuzz::Run(data, size, [](std::span<const std::uint8_t> bytes) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const soty::vision::Calibration c = soty::vision::ReadCalibrationText(text, "calib.yaml");
    std::string why;
    if (!c.IsValid(&why)) __builtin_trap();  // the reader returns only valid calibrations
  });
}
