#pragma once

#include <chrono>

namespace pdfe
{
  /// The clock of every wall-time figure pdfe reports.
  using Clock = std::chrono::steady_clock;

  /// Seconds of wall time since @p start.
  inline double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }
} // namespace pdfe
