#include <pdfe/base/exceptions.h>
#include <pdfe/scene/entries.h>

#include <cmath>
#include <sstream>

namespace pdfe::scene
{
  std::string
  to_text(const double value)
  {
    std::ostringstream s;
    s << value;
    return s.str();
  }

  std::string
  point_text(const dealii::Point<2> &p)
  {
    return "(" + to_text(p[0]) + ", " + to_text(p[1]) + ")";
  }

  std::string
  trim(const std::string &text)
  {
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first == std::string::npos)
      return "";
    const auto last = text.find_last_not_of(" \t\r\n");
    return text.substr(first, last - first + 1);
  }

  std::vector<std::string>
  split(const std::string &text, const char separator)
  {
    std::vector<std::string> pieces;
    std::string              piece;
    std::istringstream       in(text);
    while (std::getline(in, piece, separator))
      pieces.push_back(trim(piece));
    if (!text.empty() && text.back() == separator)
      pieces.emplace_back();
    return pieces;
  }

  bool
  parse_double(const std::string &text, double &value)
  {
    const std::string t = trim(text);
    if (t.empty())
      return false;
    std::size_t used = 0;
    try
      {
        value = std::stod(t, &used);
      }
    catch (const std::exception &)
      {
        return false;
      }
    return used == t.size() && std::isfinite(value);
  }

  void
  EntryOrigins::index_scene_text(const std::string &text, const std::string &source_name)
  {
    std::istringstream       in(text);
    std::string              line;
    std::vector<std::string> sections;
    for (unsigned int line_number = 1; std::getline(in, line); ++line_number)
      {
        line = trim(line.substr(0, line.find('#')));
        if (line.rfind("subsection ", 0) == 0)
          sections.push_back(trim(line.substr(11)));
        else if (line == "end" && !sections.empty())
          sections.pop_back();
        else if (line.rfind("set ", 0) == 0)
          {
            const auto  equal = line.find('=');
            std::string path;
            for (const auto &s : sections)
              path += s + "/";
            path += trim(line.substr(4, equal == std::string::npos ? std::string::npos : equal - 4));
            const std::string here = source_name + ":" + std::to_string(line_number);
            if (const auto earlier = origins.find(path); earlier != origins.end())
              throw InputError(here + ": " + path + " is set twice (first at " + earlier->second +
                               "): remove one of the two");
            origins[path] = here;
          }
      }
  }

  void
  EntryOrigins::mark_command_line(const std::string &path)
  {
    origins[path] = "command line (--set " + path + ")";
  }

  std::string
  EntryOrigins::origin(const std::string &path) const
  {
    const auto it = origins.find(path);
    return it == origins.end() ? "default" : it->second;
  }

  Entries::Entries(dealii::ParameterHandler &prm, const EntryOrigins &origins)
    : prm(prm)
    , origins(origins)
  {}

  void
  Entries::enter_subsection(const std::string &name)
  {
    prm.enter_subsection(name);
    sections.push_back(name);
  }

  void
  Entries::leave_subsection()
  {
    prm.leave_subsection();
    sections.pop_back();
  }

  std::string
  Entries::path(const std::string &name) const
  {
    std::string p;
    for (const auto &s : sections)
      p += s + "/";
    return p + name;
  }

  std::string
  Entries::where(const std::string &name) const
  {
    return origins.origin(path(name)) + ": " + path(name);
  }

  void
  Entries::fail(const std::string &name, const std::string &why) const
  {
    throw InputError(where(name) + " = " + prm.get(name) + ": " + why);
  }

  std::string
  Entries::get(const std::string &name) const
  {
    return trim(prm.get(name));
  }

  bool
  Entries::get_bool(const std::string &name) const
  {
    const std::string value = get(name);
    if (value == "true" || value == "yes")
      return true;
    if (value == "false" || value == "no")
      return false;
    fail(name, "must be true or false");
  }

  long
  Entries::get_integer(const std::string &name, const long min_value) const
  {
    const std::string text  = get(name);
    std::size_t       used  = 0;
    long              value = 0;
    try
      {
        value = std::stol(text, &used);
      }
    catch (const std::exception &)
      {
        used = 0;
      }
    if (text.empty() || used != text.size())
      fail(name, "must be an integer");
    if (value < min_value)
      fail(name, "must be >= " + std::to_string(min_value));
    return value;
  }

  double
  Entries::get_double(const std::string &name) const
  {
    double value = 0;
    if (!parse_double(get(name), value))
      fail(name, "must be a finite number");
    return value;
  }

  double
  Entries::get_double_above(const std::string &name, const double lower, const bool inclusive) const
  {
    const double value = get_double(name);
    if (inclusive ? !(value >= lower) : !(value > lower))
      {
        std::ostringstream why;
        why << "must be " << (inclusive ? ">= " : "> ") << lower;
        fail(name, why.str());
      }
    return value;
  }

  void
  Entries::check_magnitude(const std::string &name, const double value, const double lower, const double upper,
                           const std::string &unit) const
  {
    if (!(value >= lower && value <= upper))
      fail(name, "must lie in [" + to_text(lower) + ", " + to_text(upper) + "] " + unit +
                   " (pdfe works in SI units: concrete has E = 3e10 Pa, t = 0.01 m, G0 = 100 J/m^2)");
  }

  std::vector<double>
  Entries::get_doubles(const std::string &name, const unsigned int n) const
  {
    const auto pieces = split(get(name), ',');
    if (pieces.size() != n)
      fail(name, "must be a list of " + std::to_string(n) + " numbers");
    std::vector<double> values(n);
    for (unsigned int i = 0; i < n; ++i)
      if (!parse_double(pieces[i], values[i]))
        fail(name, "'" + pieces[i] + "' is not a finite number");
    return values;
  }
} // namespace pdfe::scene
