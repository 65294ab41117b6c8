#include <pdfe/io/files.h>
#include <pdfe/io/manifest.h>
#include <pdfe/io/tables.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <ostream>

namespace pdfe::io
{
  namespace fs = std::filesystem;

  void
  Table::write_csv(const std::string &path) const
  {
    write_atomically(path, [&](std::ostream &out) {
      for (std::size_t c = 0; c < columns.size(); ++c)
        out << (c ? "," : "") << columns[c];
      out << '\n';
      char buffer[32];
      for (const auto &row : rows)
        {
          for (std::size_t c = 0; c < row.size(); ++c)
            {
              std::snprintf(buffer, sizeof(buffer), "%.10g", row[c]);
              out << (c ? "," : "") << buffer;
            }
          out << '\n';
        }
    });
  }

  namespace
  {
    /// Writes the gnuplot script of @p png (its body from @p body) and runs it.
    std::string
    run_gnuplot(const std::string &png, const std::function<void(std::ostream &, const std::string &)> &body)
    {
      const std::string gnuplot = PDFE_GNUPLOT;
      if (gnuplot.empty())
        return "gnuplot was not found when pdfe was configured";
      // the script names files relative to its own folder, so it can be rerun there
      const fs::path    folder  = fs::path(png).parent_path();
      const std::string script  = png.substr(0, png.size() - 4) + ".gp";
      const std::string partial = png + ".tmp";
      note_written(png);
      // rerun by hand the script writes the PNG; pdfe has it write a
      // temporary file, renamed when it is whole
      write_atomically(script, [&](std::ostream &out) {
        out << "if (!exists('out')) out = '" << fs::path(png).filename().string() << "'\n"
            << "set terminal pngcairo size 900,600 enhanced font 'Sans,11'\n"
            << "set output out\n"
            << "set datafile separator ','\n";
        body(out, folder.string());
      });
      const std::string command = "cd '" + folder.string() + "' && '" + gnuplot + "' -e \"out='" +
                                  fs::path(partial).filename().string() + "'\" '" +
                                  fs::path(script).filename().string() + "' > /dev/null 2>&1";
      const bool ran = std::system(command.c_str()) == 0;
      if (!ran || !is_complete_png(partial))
        {
          std::remove(partial.c_str());
          return ran ? "gnuplot wrote an incomplete PNG (is the disk full?)" : "gnuplot failed on '" + script + "'";
        }
      if (std::rename(partial.c_str(), png.c_str()) != 0)
        {
          std::remove(partial.c_str());
          return "cannot rename '" + partial + "'";
        }
      return "";
    }

    std::string
    file_name(const std::string &path)
    {
      return fs::path(path).filename().string();
    }
  } // namespace

  std::string
  plot_csv(const std::string &csv, const std::string &png, const std::string &title, const std::string &x_label,
           const std::string &y_label, const std::vector<Curve> &curves)
  {
    return run_gnuplot(png, [&](std::ostream &out, const std::string &) {
      out << "set key autotitle columnhead\n"
          << "set title '" << title << "'\n"
          << "set xlabel '" << x_label << "'\nset ylabel '" << y_label << "'\n"
          << "set grid\nset key outside right\n"
          << "plot ";
      for (std::size_t k = 0; k < curves.size(); ++k)
        out << (k ? ", \\\n     " : "") << "'" << file_name(csv) << "' using " << curves[k].x_column << ":"
            << curves[k].y_column << " with " << curves[k].style << " title '" << curves[k].title << "'";
      out << "\n";
    });
  }

  std::string
  plot_map(const std::string &csv, const std::string &png, const std::string &title, const std::string &value_label,
           const double value_max, const bool zone)
  {
    return run_gnuplot(png, [&](std::ostream &out, const std::string &) {
      out << "set title '" << title << "'\n"
          << "set size ratio -1\nunset key\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
          << "set cblabel '" << value_label << "'\nset cbrange [0:" << value_max << "]\n"
          << "set palette defined (0 '#f7f7f7', 0.25 '#fdd49e', 0.5 '#fc8d59', 0.75 '#d7301f', 1 '#7f0000')\n";
      if (zone)
        out << "plot '" << file_name(csv) << "' skip 1 using 1:2:($4 > 0 ? $3 : 1/0) with points pt 5 ps 0.35 palette, "
            << "'' skip 1 using 1:($4 > 0 ? 1/0 : $2) with points pt 5 ps 0.35 lc rgb '#9ecae1'\n";
      else
        out << "plot '" << file_name(csv) << "' skip 1 using 1:2:3 with points pt 5 ps 0.35 palette\n";
    });
  }
} // namespace pdfe::io
