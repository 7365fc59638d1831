#pragma once
// SIGINT/SIGTERM handling without async-signal-unsafe work: the signals are blocked in every thread (construct
// this first in main, before any thread exists) and a dedicated thread waits for them with sigtimedwait and
// calls the handler in normal thread context.
//
// The handler is armed for the lifetime of the Armed object on_signal() returns: declare that object after
// whatever the handler touches, so it is disarmed (waiting for a handler that is running) before those die.
// A signal while no handler is armed (the scenario still loading, a design being solved, a user component's
// --check running, between two runs) ends the process at once: "<program>: stopped by signal N (…)", exit 128 + N.
// Children started with runtime::spawn or the runner's checks die with it (PR_SET_PDEATHSIG).
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

namespace dobcsim::sdk {

class StopSignals {
 public:
  /// `program`: the name the message gives.
  explicit StopSignals(std::string program = "dobcsim");
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  class [[nodiscard]] Armed {
   public:
    explicit Armed(StopSignals* owner) : owner_(owner) {}
    Armed(Armed&& other) noexcept : owner_(std::exchange(other.owner_, nullptr)) {}
    Armed& operator=(Armed&&) = delete;
    ~Armed() {
      if (owner_ != nullptr) owner_->disarm();
    }

   private:
    StopSignals* owner_;
  };
  /// Calls `handler` with the signal number once per SIGINT/SIGTERM until the returned object is destroyed. A signal
  /// that arrives while no handler is armed is remembered and delivered to the next one armed.
  Armed on_signal(std::function<void(int)> handler);

 private:
  void disarm();
  std::atomic<bool> quit_{false};
  std::mutex mutex_;  // guards handler_ and pending_, and is held while the handler runs
  std::function<void(int)> handler_;
  std::string program_;
  std::thread thread_;
};

}  // namespace dobcsim::sdk
