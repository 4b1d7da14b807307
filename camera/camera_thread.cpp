#include "camera/camera_thread.h"

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace pushbench::camera {

struct CameraThread::Impl {
  CameraRenderer renderer;
  std::function<void(const GrayImage&, double)> deliver;
  std::mutex mu;
  std::condition_variable cv;
  std::optional<SimCamera::Exposure> waiting;  // guarded by mu
  bool stop = false;                           // guarded by mu
  bool busy = false;                           // drawing one; guarded by mu
  long drawn = 0, dropped = 0;                 // guarded by mu
  std::thread thread;

  Impl(const CameraDef& def, uint64_t seed, std::function<void(const GrayImage&, double)> d)
      : renderer(def), deliver(std::move(d)) {
    renderer.set_seed(seed);
    thread = std::thread([this] { run(); });
  }

  void run() {
    GrayImage frame;
    for (;;) {
      SimCamera::Exposure e{0.0, {}, {}};
      {
        std::unique_lock lk(mu);
        cv.wait(lk, [&] { return stop || waiting; });
        if (!waiting) return;  // stopped, nothing left
        e = std::move(*waiting);
        waiting.reset();
        busy = true;
      }
      renderer.render(e.view, e.time, frame, e.occluders);
      deliver(frame, e.time);
      {
        std::lock_guard lk(mu);
        ++drawn;
        busy = false;
      }
      cv.notify_all();  // a flush() waits for this
    }
  }
};

CameraThread::CameraThread(const CameraDef& def, uint64_t seed,
                           std::function<void(const GrayImage&, double)> deliver)
    : impl_(std::make_unique<Impl>(def, seed, std::move(deliver))) {}

CameraThread::~CameraThread() {
  {
    std::lock_guard lk(impl_->mu);
    impl_->stop = true;
  }
  impl_->cv.notify_all();
  impl_->thread.join();
}

void CameraThread::draw(SimCamera::Exposure e) {
  {
    std::lock_guard lk(impl_->mu);
    if (impl_->waiting) ++impl_->dropped;
    impl_->waiting = std::move(e);
  }
  impl_->cv.notify_all();  // all: a flush() waiting on the same cv must not take the wake-up
}

void CameraThread::flush() {
  std::unique_lock lk(impl_->mu);
  impl_->cv.wait(lk, [&] { return !impl_->waiting && !impl_->busy; });
}

long CameraThread::drawn() const {
  std::lock_guard lk(impl_->mu);
  return impl_->drawn;
}

long CameraThread::dropped() const {
  std::lock_guard lk(impl_->mu);
  return impl_->dropped;
}

}  // namespace pushbench::camera
