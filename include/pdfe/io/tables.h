#pragma once

#include <string>
#include <vector>

namespace pdfe::io
{
  /// A table of numbers with named columns, written as CSV.
  struct Table
  {
    std::vector<std::string>         columns; ///< the column names
    std::vector<std::vector<double>> rows;    ///< the rows, one value per column

    /// Writes the table to @p path (atomically), %.10g per number.
    void
    write_csv(const std::string &path) const;
  };

  /// One curve of a plot: columns of a CSV file (1-based, as gnuplot counts).
  struct Curve
  {
    unsigned int x_column;        ///< the column of the abscissa
    unsigned int y_column;        ///< the column of the ordinate
    std::string  title;           ///< the curve's key in the plot
    std::string  style = "lines"; ///< gnuplot style: lines, points, linespoints
  };

  /**
   * Plots curves of @p csv into the PNG @p png with gnuplot; the gnuplot
   * script is kept next to the PNG (`.gp`) so that the figure can be redone.
   * Returns an empty string on success, else why there is no plot.
   */
  std::string
  plot_csv(const std::string &csv, const std::string &png, const std::string &title, const std::string &x_label,
           const std::string &y_label, const std::vector<Curve> &curves);

  /**
   * A map of a particle field: the CSV @p csv has columns x, y, value (one
   * header line); points coloured by value in [0, @p value_max]. With
   * @p zone, a fourth column marks the points that carry the field (1; the
   * PD particles of a hybrid) and the others (0; its FE cells), drawn in
   * blue. As plot_csv(): the script is kept, an empty string on success.
   */
  std::string
  plot_map(const std::string &csv, const std::string &png, const std::string &title, const std::string &value_label,
           double value_max, bool zone = false);
} // namespace pdfe::io
