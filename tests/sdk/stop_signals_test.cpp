// sdk::StopSignals: a SIGTERM reaches the handler whichever thread the kernel delivers it to, also a thread that
// existed before StopSignals and does not block the signal (as OpenBLAS's, started before main). Each case runs in
// a forked child, since a signal that misses the handler kills the process: the parent reads how the child ended.
#include "dobcsim/sdk/stop_signals.h"

#include <gtest/gtest.h>

#include <pthread.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>

namespace dobcsim::sdk {
namespace {

// Runs `body` in a child process; returns its wait status. The child exits 0 if body returns true, 1 if false.
int in_child(const std::function<bool()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(body() ? 0 : 1);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

std::string describe(int status) {
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "exit " + std::to_string(WEXITSTATUS(status));
}

bool wait_for(const std::atomic<int>& v, int expected) {
  for (int i = 0; i < 200 && v.load() != expected; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return v.load() == expected;
}

TEST(StopSignals, ASigtermToAThreadStartedBeforeItReachesTheHandler) {
  const int status = in_child([] {
    // A library's thread from before main: SIGTERM not blocked, and the only thread the signal is sent to.
    std::atomic<bool> quit{false};
    std::atomic<bool> up{false};
    pthread_t early{};
    std::thread library([&] {
      early = ::pthread_self();
      up = true;
      while (!quit) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    while (!up) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::atomic<int> got{0};
    bool ok = false;
    {
      StopSignals signals("test");
      const auto armed = signals.on_signal([&](int sig) { got = sig; });
      ::pthread_kill(early, SIGTERM);
      ok = wait_for(got, SIGTERM);
    }
    quit = true;
    library.join();
    return ok;
  });
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child was " << describe(status);
}

TEST(StopSignals, EachProcessDirectedSignalReachesTheHandlerOnce) {
  const int status = in_child([] {
    std::atomic<int> count{0};
    std::atomic<int> last{0};
    StopSignals signals("test");
    const auto armed = signals.on_signal([&](int sig) {
      last = sig;
      ++count;
    });
    ::kill(::getpid(), SIGINT);
    if (!wait_for(count, 1) || last != SIGINT) return false;
    ::kill(::getpid(), SIGTERM);
    return wait_for(count, 2) && last == SIGTERM;
  });
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child was " << describe(status);
}

TEST(StopSignals, ASignalWithNoHandlerArmedEndsTheProcessWith128PlusItsNumber) {
  const int status = in_child([] {
    StopSignals signals("test");
    ::kill(::getpid(), SIGTERM);
    std::this_thread::sleep_for(std::chrono::seconds(2));
    return true;  // not reached
  });
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGTERM) << "the child was " << describe(status);
}

TEST(StopSignals, ItRestoresTheDispositionsAndASecondOneIsRefused) {
  const int status = in_child([] {
    {
      StopSignals signals("test");
      try {
        StopSignals second("test");
        return false;
      } catch (const std::logic_error&) {
      }
    }
    struct sigaction now {};
    ::sigaction(SIGTERM, nullptr, &now);
    if (now.sa_handler != SIG_DFL) return false;
    StopSignals again("test");  // the first is gone: a new one may be made
    return true;
  });
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child was " << describe(status);
}

}  // namespace
}  // namespace dobcsim::sdk
