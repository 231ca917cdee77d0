#pragma once
// FFmpeg's own log (e.g. `[mjpeg @ 0x...] error count: ...` for the MJPEG files OpenCV's
// writer makes, whose last block decodes wrong) goes straight to stderr, around soty's log.
// Every cv::VideoCapture of the vision module opens after QuietVideoDecoder().

namespace soty::vision {

/// OpenCV's FFmpeg backend reads OPENCV_FFMPEG_LOGLEVEL once, when it first opens a file: sets
/// it to AV_LOG_QUIET (-8) unless the user set it (OPENCV_FFMPEG_LOGLEVEL=16 shows the
/// decoder's errors again). Call before the first cv::VideoCapture::open.
void QuietVideoDecoder();

}  // namespace soty::vision
