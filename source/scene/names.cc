// The declared names of a scene, for the message on a name that is not one.
#include <pdfe/scene/entries.h>
#include <pdfe/scene/names.h>
#include <pdfe/scene/scene.h>

#include <deal.II/base/parameter_handler.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

namespace pdfe::scene
{
  namespace
  {
    std::string
    joined(const std::vector<std::string> &sections)
    {
      std::string path;
      for (const auto &s : sections)
        path += (path.empty() ? "" : "/") + s;
      return path;
    }

    /**
     * A line as ParameterHandler reads it: without its comment, tabs as
     * blanks, no blank at either end or next to another.
     */
    std::string
    normalised(std::string line)
    {
      line = line.substr(0, line.find('#'));
      std::replace(line.begin(), line.end(), '\t', ' ');
      line = trim(line);
      for (auto twice = line.find("  "); twice != std::string::npos; twice = line.find("  "))
        line.erase(twice, 1);
      return line;
    }

    /// @p line without @p keyword ("subsection ", "set ", "include ") in either case; false if it does not start so.
    bool
    after_keyword(const std::string &line, std::string keyword, std::string &rest)
    {
      std::string upper = keyword;
      std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
      if (line.rfind(keyword, 0) != 0 && line.rfind(upper, 0) != 0)
        return false;
      rest = trim(line.substr(keyword.size()));
      return true;
    }
  } // namespace

  std::size_t
  edit_distance(const std::string &a, const std::string &b)
  {
    const auto               lower = [](unsigned char c) { return std::tolower(c); };
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
      row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i)
      {
        std::size_t diagonal = row[0];
        row[0]               = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
          {
            const std::size_t above = row[j];
            row[j]   = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1)});
            diagonal = above;
          }
      }
    return row[b.size()];
  }

  DeclaredNames::DeclaredNames()
  {
    dealii::ParameterHandler prm;
    declare_parameters(prm);
    std::ostringstream printed;
    prm.print_parameters(printed, dealii::ParameterHandler::ShortPRM);
    std::istringstream       lines(printed.str());
    std::vector<std::string> sections;
    for (std::string line; std::getline(lines, line);)
      {
        line = trim(line);
        std::string name;
        if (after_keyword(line, "subsection ", name))
          {
            subsections[joined(sections)].push_back(name);
            sections.push_back(name);
          }
        else if (line == "end" && !sections.empty())
          sections.pop_back();
        else if (after_keyword(line, "set ", name))
          entries[joined(sections)].push_back(trim(name.substr(0, name.find('='))));
      }
  }

  std::string
  DeclaredNames::unknown(const std::string &section, const std::string &name, const bool subsection) const
  {
    const auto                     &kind = subsection ? subsections : entries;
    const auto                      it   = kind.find(section);
    const std::vector<std::string>  none;
    const std::vector<std::string> &declared = it == kind.end() ? none : it->second;
    if (std::find(declared.begin(), declared.end(), name) != declared.end())
      return "";
    const std::string  what = subsection ? "subsection" : "entry";
    std::ostringstream message;
    message << (subsection ? "subsection " : "") << (section.empty() ? name : section + "/" + name) << ": no such "
            << what << (section.empty() ? " at the top level" : " in " + section);
    // the closest names, if any is close: a few letters off
    std::size_t closest = std::string::npos;
    for (const auto &d : declared)
      closest = std::min(closest, edit_distance(name, d));
    const auto quoted = [&](const std::vector<std::string> &names, const char *separator) {
      std::string text;
      for (std::size_t k = 0; k < names.size(); ++k)
        text += (k == 0                ? "'" :
                 k + 1 == names.size() ? std::string(separator) + "'" :
                                         std::string(", '")) +
                names[k] + "'";
      return text;
    };
    if (closest <= std::max<std::size_t>(2, name.size() / 3))
      {
        std::vector<std::string> best;
        for (const auto &d : declared)
          if (edit_distance(name, d) == closest)
            best.push_back(d);
        message << "; did you mean " << quoted(best, " or ") << "?";
      }
    else if (!declared.empty())
      message << " (" << (section.empty() ? "the top level" : section) << " has the "
              << (subsection ? "subsections " : "entries ") << quoted(declared, " and ") << ")";
    return message.str();
  }

  std::string
  DeclaredNames::first_unknown(const std::string &text, const std::string &label,
                               std::vector<std::string> sections) const
  {
    std::istringstream lines(text);
    unsigned int       number = 0;
    for (std::string line; std::getline(lines, line);)
      {
        ++number;
        line                   = normalised(line);
        const std::string here = label + ":" + std::to_string(number) + ": ";
        std::string       name;
        if (after_keyword(line, "subsection ", name))
          {
            if (const auto why = unknown(joined(sections), name, true); !why.empty())
              return here + why;
            sections.push_back(name);
          }
        else if ((line == "end" || line == "END") && !sections.empty())
          sections.pop_back();
        else if (after_keyword(line, "set ", name))
          {
            if (const auto why = unknown(joined(sections), trim(name.substr(0, name.find('='))), false); !why.empty())
              return here + why;
          }
        else if (after_keyword(line, "include ", name))
          {
            std::ifstream      in(name);
            std::ostringstream included;
            included << in.rdbuf();
            if (const auto why = first_unknown(included.str(), name, sections); !why.empty())
              return why;
          }
      }
    return "";
  }
} // namespace pdfe::scene
