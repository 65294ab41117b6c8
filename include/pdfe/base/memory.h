#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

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

  /// The memory a new allocation can get [bytes]: MemAvailable of /proc/meminfo, else the physical memory.
  inline double
  available_memory_bytes()
  {
    std::ifstream in("/proc/meminfo");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind("MemAvailable:", 0) == 0)
        return std::stod(line.substr(13)) * 1024;
    return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
  }

  /// @p bytes for a message: "3.2 GB", "41 MB", "7.0e+04 TB".
  inline std::string
  memory_text(const double bytes)
  {
    char text[32];
    if (bytes >= 1e15)
      std::snprintf(text, sizeof text, "%.1e TB", bytes / 1e12);
    else if (bytes >= 1e12)
      std::snprintf(text, sizeof text, "%.1f TB", bytes / 1e12);
    else if (bytes >= 1e9)
      std::snprintf(text, sizeof text, "%.1f GB", bytes / 1e9);
    else
      std::snprintf(text, sizeof text, "%.0f MB", std::ceil(bytes / 1e6));
    return text;
  }

  /// Why @p needed bytes cannot be had: "at least 2.4 TB of memory, more than
  /// the 24 GB available"; empty when they fit in the available memory.
  inline std::string
  memory_shortfall(const double needed)
  {
    const double available = available_memory_bytes();
    return needed > available ?
             "at least " + memory_text(needed) + " of memory, more than the " + memory_text(available) + " available" :
             std::string();
  }
} // namespace pdfe
