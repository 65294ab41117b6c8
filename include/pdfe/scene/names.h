#pragma once

#include <map>
#include <string>
#include <vector>

namespace pdfe::scene
{
  /**
   * The subsections and entries of a scene (those declare_parameters()
   * declares), by subsection path, to name an unknown one with the declared
   * names closest to it: "Material/Youngs modulus: no such entry in
   * Material; did you mean 'Young's modulus'?".
   */
  class DeclaredNames
  {
  public:
    /// The names of declare_parameters().
    DeclaredNames();

    /**
     * Empty when subsection path @p section ("" at the top, "Mesh/Rectangle")
     * declares a subsection (@p subsection) or an entry named @p name; else
     * why not, with the closest declared names of that kind (by edit
     * distance, regardless of case), or all of them when none is close.
     */
    std::string
    unknown(const std::string &section, const std::string &name, bool subsection) const;

    /**
     * The first `subsection` or `set` line of the scene text @p text (read
     * from @p label, starting inside the subsections @p sections) that names
     * a subsection or entry not declared, as "label:line: " and unknown();
     * the files it includes are read where they are included. Empty when
     * there is none.
     */
    std::string
    first_unknown(const std::string &text, const std::string &label, std::vector<std::string> sections = {}) const;

  private:
    std::map<std::string, std::vector<std::string>> entries, subsections;
  };

  /// The Levenshtein distance of @p a and @p b, regardless of case.
  std::size_t
  edit_distance(const std::string &a, const std::string &b);
} // namespace pdfe::scene
