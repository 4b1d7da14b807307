// How `pushbench serve` ends: SIGINT or SIGTERM from the operator, or a thread of the app that
// failed (it raises SIGUSR1 to wake the waiting thread). The signals are taken by sigwait, so
// they must be blocked before any thread starts: every thread inherits the block.
#pragma once

#include <signal.h>

#include <functional>
#include <string>

namespace pushbench::serve {

class ServeApp;

class StopSignals {
 public:
  /// Blocks SIGINT, SIGTERM and SIGUSR1 in the calling thread; call before starting threads.
  StopSignals();
  /// For ServeConfig::on_failure: wakes wait() (any thread may call it).
  static std::function<void(const std::string&)> waker();
  /// Waits for SIGINT or SIGTERM, or for `app` to fail; returns the signal (SIGINT, SIGTERM),
  /// or 0 when the app failed (its failure() says why).
  int wait(const ServeApp& app) const;

 private:
  sigset_t set_;
};

}  // namespace pushbench::serve
