#include "camera/live_source.h"

#include <atomic>
#include <mutex>
#include <thread>

namespace pushbench::camera {

struct LiveSource::Impl {
  std::unique_ptr<FrameSource> source;
  std::atomic<bool> stop{false}, ended{false};
  mutable std::mutex mu;
  GrayImage newest;
  long seq = 0, taken = 0;
  std::thread reader;
};

LiveSource::LiveSource(std::unique_ptr<FrameSource> source) : impl_(std::make_unique<Impl>()) {
  impl_->source = std::move(source);
  impl_->reader = std::thread([this] {
    GrayImage f;
    while (!impl_->stop) {
      if (!impl_->source->grab(0.0, f)) {
        impl_->ended = true;
        return;
      }
      std::lock_guard lk(impl_->mu);
      std::swap(impl_->newest, f);
      ++impl_->seq;
    }
  });
}

LiveSource::~LiveSource() {
  impl_->stop = true;
  impl_->reader.join();  // a blocked device read returns with its next frame (or its end)
}

bool LiveSource::grab(double now, GrayImage& out) {
  std::lock_guard lk(impl_->mu);
  if (impl_->seq == impl_->taken) return false;
  impl_->taken = impl_->seq;
  out = impl_->newest;
  out.time = now;
  return true;
}

bool LiveSource::frame_waiting() const {
  std::lock_guard lk(impl_->mu);
  return impl_->seq != impl_->taken;
}

long LiveSource::frames() const {
  std::lock_guard lk(impl_->mu);
  return impl_->seq;
}

bool LiveSource::ended() const { return impl_->ended; }

}  // namespace pushbench::camera
