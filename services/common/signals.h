#pragma once
// SIGINT/SIGTERM handling without async-signal-unsafe work: the signals are blocked in every thread (construct
// this first in main, before any thread exists) and a dedicated thread waits for them with sigtimedwait and
// calls `on_signal` in normal thread context.
#include <atomic>
#include <functional>
#include <thread>

namespace dobcsim::cli {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  /// Called once per SIGINT/SIGTERM with the signal number.
  void on_signal(std::function<void(int)> handler);

 private:
  std::atomic<bool> quit_{false};
  std::function<void(int)> handler_;
  std::atomic<bool> armed_{false};
  std::thread thread_;
};

}  // namespace dobcsim::cli
