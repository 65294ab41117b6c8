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

    /// the ranks that stop together (MPI_COMM_NULL: this process alone)
    MPI_Comm shared_with = MPI_COMM_NULL;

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
    if (shared_with == MPI_COMM_NULL)
      return received_signal != 0;
    // the signal of any rank (SIGTERM over SIGINT), taken as this one's
    const int mine = received_signal;
    int       any  = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, shared_with);
    if (any != 0 && mine == 0)
      received_signal = any;
    return any != 0;
  }

  bool
  stop_signal_received()
  {
    return received_signal != 0;
  }

  void
  share_stop_requests(const MPI_Comm communicator)
  {
    int ranks = 1;
    if (communicator != MPI_COMM_NULL)
      MPI_Comm_size(communicator, &ranks);
    shared_with = ranks > 1 ? communicator : MPI_COMM_NULL;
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
