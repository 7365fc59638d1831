#include "dobcsim/sdk/stop_signals.h"

#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <utility>

namespace dobcsim::sdk {

StopSignals::StopSignals(std::string program) : program_(std::move(program)) {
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
      } else {  // nothing is running that could stop cleanly: stop now rather than after the loading
        std::fprintf(stderr, "%s: stopped by signal %d (%s) before or between runs; nothing more is started\n",
                     program_.c_str(), sig, sig == SIGINT ? "SIGINT" : "SIGTERM");
        std::fflush(stderr);
        std::_Exit(128 + sig);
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
  return Armed(this);
}

void StopSignals::disarm() {
  std::lock_guard lock(mutex_);
  handler_ = nullptr;
}

}  // namespace dobcsim::sdk
