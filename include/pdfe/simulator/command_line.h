#pragma once

#include <mpi.h>

#include <ostream>
#include <string>
#include <vector>

namespace pdfe::simulator
{
  /**
   * pdfe's command line, whole: parse the arguments (without the program
   * name), read and check the scene, run it. Normal output goes to @p out,
   * error lines ("pdfe: error: ...") to @p err. Returns the exit status:
   * 0 done (a fracture test whose specimen failed included), 1 numerical
   * failure or internal error, 2 bad input, 3 stopped by SIGINT/SIGTERM.
   * The program `pdfe` is this function after MPI_Init; tests call it in
   * process.
   */
  int
  run_command_line(const std::vector<std::string> &arguments, MPI_Comm communicator, std::ostream &out,
                   std::ostream &err);
} // namespace pdfe::simulator
