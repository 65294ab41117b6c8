// What pdfe reads of a Gmsh file itself to tell a file cut short from one
// deal.II's reader cannot read: the sections and their counts.
#include <pdfe/mesh/gmsh.h>

#include <fstream>
#include <sstream>
#include <vector>

namespace pdfe::mesh
{
  namespace
  {
    /**
     * The lines of a file, numbered from 1. `complete` is false for a last
     * line without its end of line; `marker` is set when a data line was
     * expected and a section line ($...) came.
     */
    struct Lines
    {
      std::ifstream in;
      unsigned int  number   = 0;
      bool          complete = true, marker = false;

      bool
      next(std::string &line)
      {
        if (!std::getline(in, line))
          return false;
        ++number;
        complete = !in.eof();
        if (!line.empty() && line.back() == '\r')
          line.pop_back();
        return true;
      }

      /// The next line if it is a whole data line (not a section line).
      bool
      data(std::string &line)
      {
        if (!next(line) || !complete)
          return false;
        const auto first = line.find_first_not_of(" \t");
        marker           = first != std::string::npos && line[first] == '$';
        return !marker;
      }

      /// The next line as @p n numbers at least (into @p values).
      bool
      numbers(const std::size_t n, std::vector<unsigned long long> &values)
      {
        std::string line;
        if (!data(line))
          return false;
        std::istringstream in_line(line);
        values.clear();
        for (unsigned long long v = 0; values.size() < n && in_line >> v;)
          values.push_back(v);
        return values.size() == n;
      }
    };

    std::string
    first_word(const std::string &line)
    {
      std::istringstream in(line);
      std::string        word;
      in >> word;
      return word;
    }

    /**
     * Reads the data of a `$Nodes` or `$Elements` section (@p nodes) after its
     * first line, in the layout of format @p version: how many nodes or
     * elements it declares and how many of them the file holds. True when it
     * read them all or the file ended; false when a line is not what the
     * layout has there (not a truncation: deal.II's reader reports it).
     */
    bool
    count_items(Lines &lines, const bool nodes, const double version, unsigned long long &declared,
                unsigned long long &read)
    {
      std::vector<unsigned long long> v;
      std::string                     line;
      const auto                      ended = [&] { return !lines.marker && lines.in.eof(); };
      read                                  = 0;
      if (version < 4)
        {
          // format 1 and 2: the count, then one line per node or element
          if (!lines.numbers(1, v))
            return ended();
          for (declared = v[0]; read < declared; ++read)
            if (!lines.data(line))
              return ended();
          return true;
        }
      // format 4: blocks, each with a header line "... n"; 4.1 lists a block's
      // n node tags first, then its n coordinate lines
      if (!lines.numbers(2, v))
        return ended();
      const unsigned long long blocks = v[0];
      declared                        = v[1];
      for (unsigned long long b = 0; b < blocks; ++b)
        {
          if (!lines.numbers(4, v))
            return ended();
          const unsigned long long n = v[3];
          for (unsigned long long k = 0; nodes && version >= 4.1 && k < n; ++k)
            if (!lines.data(line))
              return ended();
          for (unsigned long long k = 0; k < n; ++k, ++read)
            if (!lines.data(line))
              return ended();
        }
      return true;
    }
  } // namespace

  std::string
  gmsh_truncation(const std::string &file)
  {
    Lines       lines{std::ifstream(file)};
    std::string line;
    double      version  = 2;
    bool        elements = false;
    const auto  ends     = [&] { return "the file ends in line " + std::to_string(lines.number); };
    while (lines.next(line) && first_word(line).empty())
      ;
    if (first_word(line) != "$MeshFormat" && first_word(line) != "$NOD")
      return ""; // not a Gmsh file as pdfe knows them: deal.II's reader judges it
    do
      {
        const std::string word = first_word(line);
        if (word.size() < 2 || word[0] != '$' || word.rfind("$End", 0) == 0 || word.rfind("$END", 0) == 0)
          continue;
        const bool        v1   = word == "$NOD" || word == "$ELM";
        const std::string end  = (v1 ? "$END" : "$End") + word.substr(1);
        const std::string open = word + " (line " + std::to_string(lines.number) + ")";
        if (word == "$MeshFormat")
          {
            int type = 0;
            if (!lines.next(line))
              return ends() + ", after " + open;
            std::istringstream format(line);
            if (!(format >> version >> type) || type != 0)
              return ""; // not ASCII: deal.II's reader judges it
          }
        else if (word == "$Nodes" || word == "$NOD" || word == "$Elements" || word == "$ELM")
          {
            const bool         nodes    = word == "$Nodes" || word == "$NOD";
            unsigned long long declared = 0, read = 0;
            if (!count_items(lines, nodes, v1 ? 1 : version, declared, read))
              return "";
            const std::string what = std::string(nodes ? "node" : "element") + (declared == 1 ? "" : "s");
            if (lines.in.eof() && read < declared)
              return word + " declares " + std::to_string(declared) + " " + what + ", the file ends after " +
                     std::to_string(read) + " of them (in line " + std::to_string(lines.number) + ")";
            if (lines.in.eof())
              return ends() + " inside " + open + ", without " + end;
            elements = elements || !nodes;
            // the end line follows the data at once
            if (!lines.next(line))
              return ends() + " after the " + std::to_string(declared) + " " + what + " of " + open + ", without " +
                     end;
            if (first_word(line) != end)
              return "";
            continue;
          }
        // any other section ends with its end line
        while (lines.next(line) && first_word(line) != end)
          ;
        if (first_word(line) != end)
          return ends() + " inside " + open + ", without " + end;
      }
    while (lines.next(line));
    if (!elements)
      return ends() + " without an $Elements section";
    return "";
  }
} // namespace pdfe::mesh
