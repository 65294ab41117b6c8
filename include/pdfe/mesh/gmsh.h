#pragma once

#include <string>

namespace pdfe::mesh
{
  /**
   * Whether the ASCII Gmsh file @p file (format 1, 2 or 4) ends before its
   * end: inside a section (`$Nodes`, `$Elements`, `$PhysicalNames`, ...)
   * without the section's end line, with fewer nodes or elements than the
   * section declares, or before any `$Elements` section. Why, with the
   * counts and the line, e.g. "$Elements declares 16 elements, the file ends
   * after 12 of them (in line 43)"; empty when the file is complete as far as
   * that goes (or binary: deal.II's reader judges the rest).
   */
  std::string
  gmsh_truncation(const std::string &file);
} // namespace pdfe::mesh
