#pragma once

#include <mpi.h>

#include <stdexcept>
#include <string>

namespace pdfe
{
  /**
   * SIGINT and SIGTERM ask a run to stop: from the moment a StopSignalGuard
   * exists, a signal only sets a flag that the long loops (ADR iterations,
   * linear solves, load steps, the FE reference's CG) poll, so that every
   * phase ends with the complete set of outputs.
   */
  class StopSignalGuard
  {
  public:
    StopSignalGuard();
    ~StopSignalGuard();
    StopSignalGuard(const StopSignalGuard &) = delete;
    StopSignalGuard &
    operator=(const StopSignalGuard &) = delete;

  private:
    void (*old_int)(int);
    void (*old_term)(int);
  };

  /**
   * From now on SIGINT and SIGTERM are ignored, also after the guards are
   * gone: for a program whose run has ended and written everything, so that
   * a late signal (while MPI finalises, or static objects are destroyed)
   * cannot turn its exit status into a kill.
   */
  void
  ignore_stop_signals();

  /**
   * True once SIGINT or SIGTERM arrived under a StopSignalGuard; after
   * share_stop_requests(), once it arrived at any rank of the run. Then a
   * call is collective: every rank asks at the same point of the run, and all
   * get the same answer (doc/theory.md §18.6).
   */
  bool
  stop_requested();
  /// True once SIGINT or SIGTERM arrived at this process (never collective).
  bool
  stop_signal_received();
  /**
   * From now on stop_requested() answers for all ranks of @p communicator
   * (a run that every rank carries out step for step); MPI_COMM_NULL: for
   * this process alone again, as before MPI_Finalize.
   */
  void
  share_stop_requests(MPI_Comm communicator);

  /// Asks to stop as the signal @p signal would (a watchdog in a test, for one).
  void
  request_stop(int signal);

  /// Forgets a stop request, for a program that runs several simulations.
  void
  clear_stop_request();

  /// "SIGINT" or "SIGTERM", the signal that asked to stop; empty when none did.
  std::string
  stop_signal_name();

  /// Thrown where a phase cannot finish (set-up, the FE reference) after a stop request.
  class StopRequested : public std::runtime_error
  {
  public:
    StopRequested()
      : std::runtime_error("stopped by " + stop_signal_name())
    {}
  };

  /// Throws StopRequested when a stop was asked for.
  inline void
  throw_if_stop_requested()
  {
    if (stop_requested())
      throw StopRequested();
  }
} // namespace pdfe
