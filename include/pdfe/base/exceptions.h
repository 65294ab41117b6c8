#pragma once

#include <stdexcept>
#include <string>

namespace pdfe
{
  /**
   * A user error: a bad scene entry, an unreadable mesh, a load on a boundary the
   * mesh does not have. The message is one line that names the bad value and
   * where it came from. The program exits with status 2 and writes nothing.
   */
  class InputError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * A numerical failure: non-finite values, divergence, no convergence within
   * the iteration limit. The program exits with status 1.
   */
  class NumericalFailure : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * A linear stiffness with a mechanism (after fracture): the particle where
   * it showed (the Cholesky pivot that was not positive, or the particle that
   * moved farthest), so that a fracture driver can release it.
   */
  class MechanismFailure : public NumericalFailure
  {
  public:
    /// A mechanism at particle @p particle_, with the message @p message.
    MechanismFailure(const std::string &message, const unsigned int particle_)
      : NumericalFailure(message)
      , particle(particle_)
    {}
    unsigned int particle; ///< the particle where the mechanism was found
  };

  /// Throws InputError(message) unless @p condition holds.
  inline void
  require_input(const bool condition, const std::string &message)
  {
    if (!condition)
      throw InputError(message);
  }
} // namespace pdfe
