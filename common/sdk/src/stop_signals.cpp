#include "dobcsim/sdk/stop_signals.h"

#include <signal.h>

#include <ctime>

namespace dobcsim::sdk {

StopSignals::StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  thread_ = std::thread([this, set] {
    const timespec tick{0, 100'000'000};
    while (!quit_) {
      const int sig = sigtimedwait(&set, nullptr, &tick);
      if (sig <= 0) continue;
      std::lock_guard lock(mutex_);
      if (handler_) {
        handler_(sig);
      } else {
        pending_ = sig;  // e.g. Ctrl-C while the scenario is still loading: acted on as soon as a handler is armed
      }
    }
  });
}

StopSignals::~StopSignals() {
  quit_ = true;
  thread_.join();
}

StopSignals::Armed StopSignals::on_signal(std::function<void(int)> handler) {
  std::lock_guard lock(mutex_);
  handler_ = std::move(handler);
  if (pending_ != 0 && handler_) {
    handler_(pending_);
    pending_ = 0;
  }
  return Armed(this);
}

void StopSignals::disarm() {
  std::lock_guard lock(mutex_);
  handler_ = nullptr;
}

}  // namespace dobcsim::sdk
