#pragma once

#include <pdfe/base/registry.h>
#include <pdfe/solvers/parameters.h>

#include <memory>
#include <vector>

namespace pdfe::solvers
{
  /**
   * One stage of a load history (doc/theory.md §5.3): a load factor to reach
   * and hold until equilibrium with no bond above the critical stretch, at
   * once, or by a ramp that raises it every ADR iteration.
   */
  struct LoadStage
  {
    unsigned int index     = 0; ///< 0 .. count - 1
    unsigned int count     = 1; ///< stages of the protocol
    double       factor    = 1; ///< the load factor at the end of the stage
    double       start     = 0; ///< a ramp's first load factor
    double       ramp_rate = 0; ///< > 0: the load factor grows by this every iteration from start

    /// Whether the stage is a ramp.
    bool
    ramp() const
    {
      return ramp_rate > 0;
    }
  };

  /**
   * A load protocol: the stages of the load history. Each protocol is one
   * small class registered in its own file (source/solvers/load_protocol/).
   */
  class LoadProtocol
  {
  public:
    virtual ~LoadProtocol() = default;

    /// The stages of the load history, in order.
    virtual std::vector<LoadStage>
    stages() const = 0;
  };

  /// The load protocols by name (Loading/Protocol).
  using LoadProtocolRegistry = Registry<LoadProtocol, const Loading &>;
} // namespace pdfe::solvers

PDFE_DECLARE_REGISTRY(pdfe::Registry<pdfe::solvers::LoadProtocol, const pdfe::solvers::Loading &>)
