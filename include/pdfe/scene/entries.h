#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <map>
#include <string>
#include <vector>

namespace pdfe::scene
{
  /**
   * Remembers where each scene entry got its value: a line of the scene file,
   * the command line, or the built-in default. Error messages quote it.
   */
  class EntryOrigins
  {
  public:
    /// Records the line of every `set` in @p text, read from @p source_name.
    void
    index_scene_text(const std::string &text, const std::string &source_name);

    /// Marks @p path ("Section/Entry") as set by `--set` on the command line.
    void
    mark_command_line(const std::string &path);

    /// "scene.prm:12", "command line (--set Section/Entry)" or "default".
    std::string
    origin(const std::string &path) const;

  private:
    std::map<std::string, std::string> origins;
  };

  /**
   * Reads typed scene entries from a ParameterHandler and checks their range,
   * throwing InputError with a message of the form
   * `scene.prm:12: Material/Young's modulus = -3: must be > 0`.
   */
  class Entries
  {
  public:
    /// The entries of @p prm, with where each came from.
    Entries(dealii::ParameterHandler &prm, const EntryOrigins &origins);

    /// Enters subsection @p name.
    void
    enter_subsection(const std::string &name);
    /// Leaves the subsection.
    void
    leave_subsection();

    /// The text of entry @p name.
    std::string
    get(const std::string &name) const;
    /// Entry @p name as true or false; InputError otherwise.
    bool
    get_bool(const std::string &name) const;
    /// Entry @p name as an integer of at least @p min_value; InputError otherwise.
    long
    get_integer(const std::string &name, long min_value) const;
    /// Entry @p name as a finite number; InputError otherwise.
    double
    get_double(const std::string &name) const;
    /// A finite double greater than @p lower (or >= when @p inclusive).
    double
    get_double_above(const std::string &name, double lower, bool inclusive = false) const;
    /**
     * Fails unless @p value of entry @p name lies in [@p lower, @p upper] @p unit:
     * the sanity range of a material constant in SI units, inside which every
     * derived quantity (micromodulus, forces, energies) is a normal double, and
     * outside which a value is almost surely in the wrong unit.
     */
    void
    check_magnitude(const std::string &name, double value, double lower, double upper, const std::string &unit) const;

    /// A comma-separated list of finite doubles with exactly @p n entries.
    std::vector<double>
    get_doubles(const std::string &name, unsigned int n) const;

    /// "Section/Sub/name" for the current subsection.
    std::string
    path(const std::string &name) const;

    /// "scene.prm:12: Section/Sub/name": the entry and where its value came from.
    std::string
    where(const std::string &name) const;

    /// Throws InputError naming the entry, its value, its origin and @p why.
    [[noreturn]] void
    fail(const std::string &name, const std::string &why) const;

  private:
    dealii::ParameterHandler &prm;
    const EntryOrigins       &origins;
    std::vector<std::string>  sections;
  };

  /// Parses @p text as one finite double; false when it is not one.
  bool
  parse_double(const std::string &text, double &value);

  /// Splits @p text at @p separator and trims white space from each piece.
  std::vector<std::string>
  split(const std::string &text, char separator);

  /// @p value as the shortest text that a stream writes by default.
  std::string
  to_text(double value);

  /// "(x, y)".
  std::string
  point_text(const dealii::Point<2> &p);

  /// @p text without leading and trailing white space.
  std::string
  trim(const std::string &text);
} // namespace pdfe::scene
