#pragma once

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

  /// True once SIGINT or SIGTERM arrived under a StopSignalGuard.
  bool
  stop_requested();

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
