#include "signals.h"

#include <signal.h>

#include <ctime>

namespace dobcsim::cli {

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
      if (sig > 0 && armed_) handler_(sig);
    }
  });
}

StopSignals::~StopSignals() {
  quit_ = true;
  thread_.join();
}

void StopSignals::on_signal(std::function<void(int)> handler) {
  handler_ = std::move(handler);
  armed_ = true;
}

}  // namespace dobcsim::cli
