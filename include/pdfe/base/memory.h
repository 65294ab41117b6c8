#pragma once

#include <fstream>
#include <string>

namespace pdfe
{
  /// A field of /proc/self/status in MiB (VmRSS: resident memory, VmHWM: its peak); 0 if absent.
  inline double
  status_mib(const std::string &field)
  {
    std::ifstream in("/proc/self/status");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind(field + ":", 0) == 0)
        return std::stod(line.substr(field.size() + 1)) / 1024;
    return 0;
  }

  /// Resets the peak resident memory VmHWM to the current VmRSS (Linux: writing 5 to clear_refs).
  inline void
  reset_peak_memory()
  {
    std::ofstream("/proc/self/clear_refs") << "5";
  }
} // namespace pdfe
