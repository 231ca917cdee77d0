// A simulated game rendered to overhead video (lossless, harsh light + noise + blur + JPEG,
// tilted with lens distortion), read back by soty-record video and measured against its
// truth: the accuracy numbers.
#include "vision_test_util.hpp"

namespace vision_test {
namespace {

TEST_F(Vision, CleanLosslessVideoMeetsTheNumbers) {
  ExpectMeetsTheNumbers(RenderAndRead("clean", "--codec ffv1 --duration 2"));
}

TEST_F(Vision, UnevenLightNoiseBlurAndJpegMeetTheNumbers) {
  ExpectMeetsTheNumbers(RenderAndRead(
      "harsh", "--vignetting 0.4 --gradient 0.2 --flicker 0.15 --noise 4 --exposure 0.008 "
               "--quality 80 --seed 3 --start 3 --duration 2"));
}

TEST_F(Vision, TiltedCameraWithLensDistortionMeetsTheNumbers) {
  ExpectMeetsTheNumbers(RenderAndRead(
      "tilted", "--tilt 20 --camera-height 1.8 --k1 -0.12 --k2 0.02 --noise 2 --duration 2"));
}

}  // namespace
}  // namespace vision_test
