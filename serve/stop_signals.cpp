#include "serve/stop_signals.h"

#include <pthread.h>
#include <unistd.h>

#include "serve/serve_app.h"

namespace pushbench::serve {

StopSignals::StopSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGINT);
  sigaddset(&set_, SIGTERM);
  sigaddset(&set_, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
}

std::function<void(const std::string&)> StopSignals::waker() {
  return [](const std::string&) { ::kill(::getpid(), SIGUSR1); };
}

int StopSignals::wait(const ServeApp& app) const {
  for (;;) {
    // A failure is looked at before each wait too: it may have come before this thread waited.
    if (app.failure()) return 0;
    int sig = 0;
    if (sigwait(&set_, &sig) != 0) continue;
    if (sig == SIGINT || sig == SIGTERM) return app.failure() ? 0 : sig;
  }
}

}  // namespace pushbench::serve
