#include <pdfe/base/stop_signal.h>

#include <atomic>
#include <csignal>

namespace pdfe
{
  namespace
  {
    // lock-free, so both a signal handler and another thread may set it
    std::atomic<int> received_signal{0};
    static_assert(std::atomic<int>::is_always_lock_free);

    /// after ignore_stop_signals(): no guard gives the signals their old handlers back
    std::atomic<bool> ignoring{false};

    void
    on_stop_signal(const int s)
    {
      received_signal = s;
    }
  } // namespace

  StopSignalGuard::StopSignalGuard()
    : old_int(std::signal(SIGINT, on_stop_signal))
    , old_term(std::signal(SIGTERM, on_stop_signal))
  {}

  StopSignalGuard::~StopSignalGuard()
  {
    if (ignoring)
      return;
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }

  void
  ignore_stop_signals()
  {
    ignoring = true;
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
  }

  bool
  stop_requested()
  {
    return received_signal != 0;
  }

  void
  request_stop(const int signal)
  {
    received_signal = signal;
  }

  void
  clear_stop_request()
  {
    received_signal = 0;
  }

  std::string
  stop_signal_name()
  {
    const int s = received_signal;
    return s == 0 ? "" : s == SIGINT ? "SIGINT" : s == SIGTERM ? "SIGTERM" : "signal " + std::to_string(s);
  }
} // namespace pdfe
