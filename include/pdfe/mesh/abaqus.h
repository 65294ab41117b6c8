#pragma once

#include <pdfe/mesh/boundary.h>

#include <string>

namespace pdfe::mesh
{
  /**
   * The node sets (*NSET, *NODE NSET=), element sets (*ELSET, *ELEMENT
   * ELSET=, with GENERATE or by set names) and element surfaces (*SURFACE,
   * "element or set, S<face>") of the Abaqus file @p file, its coordinates
   * scaled by @p length_unit [m per file unit]. Lines it cannot read are left
   * to the mesh reader, which reports them.
   */
  BoundaryNames
  abaqus_boundary_names(const std::string &file, double length_unit);

  /**
   * Whether the Abaqus file @p file ends before its end: a *PART, *ASSEMBLY,
   * *INSTANCE or *STEP without its *END line. Why, with the line numbers
   * and where the file ends (deal.II's reader takes such a file for whole,
   * with the elements it has); empty when no block is left open.
   */
  std::string
  abaqus_truncation(const std::string &file);

  /**
   * What is wrong with the Abaqus file @p file, with its line number, as far
   * as pdfe reads it: no *NODE, no *ELEMENT, a node line that is not "label,
   * x, y", an element without 4 nodes or with a node no *NODE line defines.
   * Empty when pdfe finds nothing (then deal.II's reader's message stands).
   */
  std::string
  abaqus_problem(const std::string &file);
} // namespace pdfe::mesh
