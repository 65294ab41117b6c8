#pragma once

#include <deal.II/base/exceptions.h>

#include <mpi.h>

#include <iostream>
#include <sstream>
#include <streambuf>
#include <string>

namespace pdfe
{
  /// The longest message pdfe prints for one error [characters]; a longer one is cut.
  constexpr std::size_t max_message_length = 1000;

  /// The longest word of a message [characters]: a longer one (a value echoed) is cut.
  constexpr std::size_t max_word_length = 120;

  /**
   * @p text as one line: each run of white space (newlines too) one blank,
   * other control characters (a NUL byte) '?', a word longer than
   * max_word_length cut with its length said (a 10 MB value is not echoed),
   * and the whole at most max_message_length characters.
   */
  std::string
  one_line(const std::string &text);

  /**
   * The non-empty @p message of the lowest rank of @p communicator that has
   * one, on every rank (empty: no rank has one). Collective: a run that every
   * rank carries out step for step fails on all ranks or on none.
   */
  std::string
  first_message_over_ranks(const std::string &message, MPI_Comm communicator);

  /// What a deal.II exception says (its "additional information", not the stack), as one line.
  std::string
  library_message(const dealii::ExceptionBase &e);

  /**
   * Takes what is printed on @p stream (std::cerr by default) while it
   * exists: deal.II's parsers print their diagnosis there before they throw,
   * and pdfe's message is one line that may quote it; tests take a run's
   * output this way.
   */
  class StreamCapture
  {
  public:
    /// Starts capturing what is written to @p stream.
    explicit StreamCapture(std::ostream &stream = std::cerr);
    ~StreamCapture();
    StreamCapture(const StreamCapture &) = delete;
    StreamCapture &
    operator=(const StreamCapture &) = delete;

    /// What was printed so far.
    std::string
    text() const
    {
      return captured.str();
    }

  private:
    std::ostream      &stream;
    std::ostringstream captured;
    std::streambuf    *original;
  };
} // namespace pdfe
