// pdfe: peridynamic fracture on the barycentres of a quad finite-element mesh
// (Ni, Zhu, Zhao & Li, Eng. Fract. Mech. 2017), with an FE reference.
// `pdfe --help` lists the options, the exit statuses and examples; the
// command line itself is simulator::run_command_line().
#include <pdfe/base/stop_signal.h>
#include <pdfe/simulator/command_line.h>

#include <deal.II/base/mpi.h>

#include <csignal>
#include <iostream>
#include <pthread.h>

namespace
{
  /// SIGINT and SIGTERM ask to stop from the program's first line (and again after MPI_Init below)
  const pdfe::StopSignalGuard early_stop_guard;
} // namespace

int
main(int argc, char **argv)
{
  try
    {
      // MPI_Init sets handlers of its own: SIGINT and SIGTERM wait (blocked)
      // until ours are back, then ask to stop
      sigset_t stop_signals;
      sigemptyset(&stop_signals);
      sigaddset(&stop_signals, SIGINT);
      sigaddset(&stop_signals, SIGTERM);
      pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
      // threads: all cores (deal.II's choice for one process), unless --threads limits them
      dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, dealii::numbers::invalid_unsigned_int);
      const pdfe::StopSignalGuard              stop_guard;
      pthread_sigmask(SIG_UNBLOCK, &stop_signals, nullptr);
      // the log reaches a file or a pipe as it is written (tail -f, tee)
      std::cout << std::unitbuf;
      const int status = pdfe::simulator::run_command_line(std::vector<std::string>(argv + 1, argv + argc),
                                                           MPI_COMM_WORLD, std::cout, std::cerr);
      // the run has ended and written everything: a signal from now on (while
      // MPI finalises, in any thread) cannot turn the status into a kill
      // (before: exit 143 for a SIGTERM that came in the last milliseconds)
      pdfe::ignore_stop_signals();
      return status;
    }
  catch (const std::exception &e)
    {
      std::cerr << "pdfe: internal error: " << e.what() << std::endl;
      return 1;
    }
}
