#include "camera/live_source.h"

#include <atomic>
#include <thread>

#include "camera/frame_latch.h"

namespace pushbench::camera {

struct LiveSource::Impl {
  std::unique_ptr<FrameSource> source;
  std::atomic<bool> stop{false}, ended{false};
  FrameLatch frames;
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
      impl_->frames.put(f);
    }
  });
}

LiveSource::~LiveSource() {
  impl_->stop = true;
  impl_->reader.join();  // a blocked device read returns with its next frame (or its end)
}

bool LiveSource::grab(double now, GrayImage& out) { return impl_->frames.take(now, out); }

bool LiveSource::frame_waiting() const { return impl_->frames.waiting(); }

long LiveSource::frames() const { return impl_->frames.frames(); }

bool LiveSource::ended() const { return impl_->ended; }

}  // namespace pushbench::camera
