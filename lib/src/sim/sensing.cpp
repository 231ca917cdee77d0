#include "soty/sim/sensing.hpp"

#include <cmath>
#include <cstdio>

#include "soty/core/error.hpp"

namespace soty::sim {


bool SensingDef::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

void SensingDef::Hash(Hasher& h) const {
  h.Str("sensing");
  opt::HashAll(*this, h);
}

Camera::Camera(const SensingDef& def, double frame_period, std::uint64_t seed)
    : def_(def),
      frame_period_(frame_period),
      latency_frames_(static_cast<int>(std::lround(def.vision_latency / frame_period))),
      rng_(Mix64(seed ^ 0x64726f7066726d73ULL)) {
  std::string why;
  if (!def.IsValid(&why)) throw UsageError("sensing: " + why);
  if (!(frame_period > 0)) throw UsageError("sensing: frame_period must be positive");
}

bool Camera::CameraFrameAt(std::int64_t frame) const {
  if (frame == 0 || !(def_.camera_period > 0)) return true;
  // The first frame at or after each multiple of the period (a small tolerance so that a
  // period of exactly k frames takes every k-th frame despite rounding).
  auto index = [&](std::int64_t f) {
    return static_cast<std::int64_t>(
        std::floor(static_cast<double>(f) * frame_period_ / def_.camera_period + 1e-9));
  };
  return index(frame) > index(frame - 1);
}

SensedFrame Camera::Sense(World& world) {
  world.Observe(&camera_);
  const std::int64_t f = frame_++;
  SensedFrame out;
  out.camera = &camera_;
  out.taken = CameraFrameAt(f);
  // Drawn only when drops are on, once for every camera frame after the first.
  if (out.taken && f > 0 && def_.frame_drop > 0 && Uniform01(rng_) < def_.frame_drop) {
    out.taken = false;
    out.observed = false;
  }
  if (out.taken && latency_frames_ == 0) {
    // No latency: the frame reaches the host at once (the queue below, without its copies).
    host_frame_ = f;
    host_.time = camera_.time;
    host_.ball = camera_.ball;
    host_.robots.assign(camera_.robots.begin(), camera_.robots.end());
    out.delivered = true;
    out.host = &host_;
    out.age = 0.0;
    return out;
  }
  if (out.taken) in_flight_.emplace_back(f, camera_);
  out.delivered = f == 0;
  while (!in_flight_.empty() && in_flight_.front().first + latency_frames_ <= f) {
    out.delivered = true;
    host_frame_ = in_flight_.front().first;
    host_ = std::move(in_flight_.front().second);
    in_flight_.pop_front();
  }
  if (host_frame_ < 0) {
    // Before the first frame arrives the host has the first one (the view at the start).
    host_frame_ = in_flight_.front().first;
    host_ = in_flight_.front().second;
  }
  out.host = &host_;
  out.age = static_cast<double>(f - host_frame_) * frame_period_;
  return out;
}

}  // namespace soty::sim
