// What pdfe reads of an Abaqus input file itself: the names of its node
// sets, element sets and surfaces (boundary selectors), and a diagnosis with
// line numbers when deal.II's reader fails on it.
#include <pdfe/base/messages.h>
#include <pdfe/mesh/abaqus.h>
#include <pdfe/scene/entries.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

namespace pdfe::mesh
{
  namespace
  {
    std::string
    upper(std::string s)
    {
      std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::toupper(c); });
      return s;
    }

    bool
    parse_label(const std::string &text, long &label)
    {
      char *end = nullptr;
      label     = std::strtol(text.c_str(), &end, 10);
      return !text.empty() && *end == '\0' && label > 0;
    }

    /**
     * What pdfe reads of an Abaqus input file: nodes, elements (their nodes
     * in order), node sets, element sets and element surfaces. Set names are
     * kept in upper case (Abaqus names are not case sensitive), with the
     * spelling of their first definition for messages.
     */
    struct AbaqusSets
    {
      std::map<long, dealii::Point<2>>                         nodes;
      std::map<long, std::vector<long>>                        elements;
      std::map<std::string, std::set<long>>                    node_sets, element_sets;
      std::map<std::string, std::vector<std::pair<long, int>>> surfaces; ///< element, face 1..n
      std::map<std::string, std::string>                       spelling;
      std::map<long, unsigned int>                             element_line; ///< line number of each element
      unsigned int                                             n_lines = 0, n_element_keywords = 0;
      std::string first_problem; ///< of a data line that is not what its block holds, with its line number
      /// *PART, *ASSEMBLY, *INSTANCE and *STEP not ended (by *END PART, ...) yet, with their line numbers
      std::vector<std::pair<std::string, unsigned int>> open;
      std::string                                       keyword; ///< the last keyword line's keyword
      unsigned int keyword_line = 0, n_data = 0;                 ///< its line number and the data lines after it

      void
      read(std::istream &in);

    private:
      /// Keeps track of the blocks that *END keywords close, and of the last keyword.
      void
      note_keyword(const std::string &keyword);

      /// The labels of a data line of *NSET / *ELSET: numbers, names of sets
      /// of the same kind, or with GENERATE "first, last[, step]" (of the
      /// labels defined so far).
      void
      add_members(const std::vector<std::string> &tokens, const bool generate,
                  const std::map<long, dealii::Point<2>> *nodes_or_null, std::set<long> &members,
                  const std::map<std::string, std::set<long>> &sets) const;
    };

    void
    AbaqusSets::add_members(const std::vector<std::string> &tokens, const bool generate,
                            const std::map<long, dealii::Point<2>> *nodes_or_null, std::set<long> &members,
                            const std::map<std::string, std::set<long>> &sets) const
    {
      if (generate)
        {
          long first = 0, last = 0, step = 1;
          if (tokens.size() < 2 || !parse_label(tokens[0], first) || !parse_label(tokens[1], last) ||
              (tokens.size() > 2 && !parse_label(tokens[2], step)))
            return;
          const auto add_range = [&](const auto &defined) {
            for (auto it = defined.lower_bound(first); it != defined.end() && it->first <= last; ++it)
              if ((it->first - first) % step == 0)
                members.insert(it->first);
          };
          if (nodes_or_null != nullptr)
            add_range(*nodes_or_null);
          else
            add_range(elements);
          return;
        }
      for (const auto &token : tokens)
        if (long label = 0; parse_label(token, label))
          members.insert(label);
        else if (const auto set = sets.find(upper(token)); set != sets.end())
          members.insert(set->second.begin(), set->second.end());
    }

    void
    AbaqusSets::note_keyword(const std::string &word)
    {
      keyword      = word;
      keyword_line = n_lines;
      n_data       = 0;
      std::string compact; // Abaqus keywords may be written with blanks: *END PART, *ENDPART
      for (const char c : word)
        if (c != ' ' && c != '\t')
          compact += c;
      for (const char *container : {"PART", "ASSEMBLY", "INSTANCE", "STEP"})
        if (compact == std::string("*") + container)
          open.emplace_back(compact, n_lines);
        else if (compact == std::string("*END") + container && !open.empty() &&
                 open.back().first.substr(1) == container)
          open.pop_back();
    }

    void
    AbaqusSets::read(std::istream &in)
    {
      enum class Block
      {
        other,
        node,
        element,
        node_set,
        element_set,
        surface
      };
      Block       block = Block::other;
      std::string name; // of the set or surface the data lines belong to
      bool        generate = false;
      std::string line;
      while (std::getline(in, line))
        {
          ++n_lines;
          const auto problem = [&](const std::string &what) {
            if (first_problem.empty())
              first_problem = "line " + std::to_string(n_lines) + ": '" + one_line(line) + "' " + what;
          };
          if (line.rfind("**", 0) == 0)
            continue;
          const auto tokens = scene::split(line, ',');
          if (line.rfind('*', 0) == 0)
            {
              // a keyword line: *KEYWORD, PARAMETER=VALUE, ...
              const std::string keyword = upper(tokens[0]);
              note_keyword(keyword);
              std::map<std::string, std::string> parameters;
              for (std::size_t k = 1; k < tokens.size(); ++k)
                {
                  const auto equal = tokens[k].find('=');
                  parameters[upper(scene::trim(tokens[k].substr(0, equal)))] =
                    equal == std::string::npos ? "" : scene::trim(tokens[k].substr(equal + 1));
                }
              const auto named = [&](const std::string &key) {
                const auto it = parameters.find(key);
                if (it == parameters.end() || it->second.empty())
                  return std::string();
                spelling.emplace(upper(it->second), it->second);
                return upper(it->second);
              };
              generate = parameters.count("GENERATE") > 0;
              block    = Block::other;
              name.clear();
              if (keyword == "*NODE")
                {
                  block = Block::node;
                  name  = named("NSET");
                }
              else if (keyword == "*ELEMENT")
                {
                  block = Block::element;
                  name  = named("ELSET");
                  ++n_element_keywords;
                }
              else if (keyword == "*NSET")
                {
                  block = Block::node_set;
                  name  = named("NSET");
                  // *NSET, NSET=A, ELSET=B: the nodes of the elements of B
                  if (const auto of = element_sets.find(named("ELSET")); !name.empty() && of != element_sets.end())
                    for (const long e : of->second)
                      if (const auto element = elements.find(e); element != elements.end())
                        node_sets[name].insert(element->second.begin(), element->second.end());
                }
              else if (keyword == "*ELSET")
                {
                  block = Block::element_set;
                  name  = named("ELSET");
                }
              else if (keyword == "*SURFACE" && upper(parameters["TYPE"]) != "NODE")
                {
                  block = Block::surface;
                  name  = named("NAME");
                }
              if (name.empty() && block != Block::node && block != Block::element)
                block = Block::other;
              continue;
            }
          if (tokens.empty() || (tokens.size() == 1 && tokens[0].empty()))
            continue;
          ++n_data;
          long label = 0;
          switch (block)
            {
              case Block::node:
                if (double x = 0, y = 0; tokens.size() >= 3 && parse_label(tokens[0], label) &&
                                         scene::parse_double(tokens[1], x) && scene::parse_double(tokens[2], y))
                  {
                    nodes[label] = dealii::Point<2>(x, y);
                    if (!name.empty())
                      node_sets[name].insert(label);
                  }
                else
                  problem("is not a node 'label, x, y'");
                break;
              case Block::element:
                if (parse_label(tokens[0], label))
                  {
                    std::vector<long> element_nodes;
                    for (std::size_t k = 1; k < tokens.size(); ++k)
                      if (long node = 0; parse_label(tokens[k], node))
                        element_nodes.push_back(node);
                    elements[label]     = element_nodes;
                    element_line[label] = n_lines;
                    if (!name.empty())
                      element_sets[name].insert(label);
                  }
                else
                  problem("is not an element 'label, node, node, ...'");
                break;
              case Block::node_set:
                add_members(tokens, generate, &nodes, node_sets[name], node_sets);
                break;
              case Block::element_set:
                add_members(tokens, generate, nullptr, element_sets[name], element_sets);
                break;
              case Block::surface:
                // element or element set, face: "12, S3" (S or E and the face number)
                if (tokens.size() >= 2 && tokens[1].size() >= 2 &&
                    std::isdigit(static_cast<unsigned char>(tokens[1].back())))
                  {
                    const int face = tokens[1].back() - '0';
                    if (parse_label(tokens[0], label))
                      surfaces[name].emplace_back(label, face);
                    else if (const auto set = element_sets.find(upper(tokens[0])); set != element_sets.end())
                      for (const long e : set->second)
                        surfaces[name].emplace_back(e, face);
                  }
                break;
              case Block::other:
                break;
            }
        }
    }
  } // namespace

  BoundaryNames
  abaqus_boundary_names(const std::string &file, const double length_unit)
  {
    AbaqusSets    sets;
    std::ifstream in(file);
    sets.read(in);
    if (sets.nodes.empty())
      return {};

    dealii::Point<2> low = sets.nodes.begin()->second, high = low;
    for (const auto &[label, p] : sets.nodes)
      for (unsigned int d = 0; d < 2; ++d)
        low[d] = std::min(low[d], p[d]), high[d] = std::max(high[d], p[d]);
    const double extent = length_unit * std::max(high[0] - low[0], high[1] - low[1]);
    const double step   = extent > 0 ? 1e-9 * extent : 1;

    // the edges of an element: consecutive nodes around it (one edge for a line element)
    const auto add_edge = [&](std::set<EdgeKey> &edges, const long a, const long b) {
      const auto p = sets.nodes.find(a), q = sets.nodes.find(b);
      if (p != sets.nodes.end() && q != sets.nodes.end() && a != b)
        edges.insert(edge_key(length_unit * p->second, length_unit * q->second, step));
    };
    std::map<std::string, std::set<EdgeKey>> edges_of;
    for (const auto &[label, element_nodes] : sets.elements)
      for (std::size_t k = 0, n = element_nodes.size(); n >= 2 && k < (n == 2 ? 1 : n); ++k)
        {
          const long a = element_nodes[k], b = element_nodes[(k + 1) % n];
          for (const auto &[name, members] : sets.element_sets)
            if (members.count(label) > 0)
              add_edge(edges_of[name], a, b);
          for (const auto &[name, members] : sets.node_sets)
            if (members.count(a) > 0 && members.count(b) > 0)
              add_edge(edges_of[name], a, b);
        }
    for (const auto &[name, faces] : sets.surfaces)
      for (const auto &[label, face] : faces)
        if (const auto element = sets.elements.find(label); element != sets.elements.end())
          if (const auto n = element->second.size(); n >= 3 && face >= 1 && face <= static_cast<int>(n))
            add_edge(edges_of[name], element->second[face - 1], element->second[face % n]);

    // every set and surface is a name, also one without an edge (a single node)
    for (const auto *kind : {&sets.node_sets, &sets.element_sets})
      for (const auto &[name, members] : *kind)
        edges_of[name];
    for (const auto &[name, faces] : sets.surfaces)
      edges_of[name];
    BoundaryNames names;
    for (auto &[name, edges] : edges_of)
      {
        NamedBoundary &named = names[sets.spelling[name]];
        named.edges          = std::make_shared<const std::set<EdgeKey>>(std::move(edges));
        named.step           = step;
      }
    return names;
  }

  std::string
  abaqus_truncation(const std::string &file)
  {
    AbaqusSets    sets;
    std::ifstream in(file);
    sets.read(in);
    if (sets.open.empty())
      return "";
    const auto &[keyword, line] = sets.open.back();
    return keyword + " (line " + std::to_string(line) + ") has no *END " + keyword.substr(1) +
           ": the file ends in line " + std::to_string(sets.n_lines) + ", " + std::to_string(sets.n_data) +
           (sets.n_data == 1 ? " line" : " lines") + " into the " + sets.keyword + " block of line " +
           std::to_string(sets.keyword_line);
  }

  std::string
  abaqus_problem(const std::string &file)
  {
    AbaqusSets    sets;
    std::ifstream in(file);
    sets.read(in);
    const std::string ends = "the file ends in line " + std::to_string(sets.n_lines);
    if (!sets.first_problem.empty())
      return sets.first_problem;
    if (sets.nodes.empty())
      return "no *NODE line defines a node (" + ends + ")";
    if (sets.n_element_keywords == 0)
      return std::to_string(sets.nodes.size()) + " nodes and no *ELEMENT (" + ends + ")";
    for (const auto &[label, element_nodes] : sets.elements)
      {
        const std::string element =
          "element " + std::to_string(label) + " (line " + std::to_string(sets.element_line[label]) + ")";
        if (element_nodes.size() != 4)
          return element + " has " + std::to_string(element_nodes.size()) +
                 (element_nodes.size() == 1 ? " node" : " nodes") + "; pdfe reads quadrilaterals of 4 nodes";
        for (const long node : element_nodes)
          if (sets.nodes.count(node) == 0)
            return element + " refers to node " + std::to_string(node) + ", which no *NODE line defines";
      }
    return "";
  }
} // namespace pdfe::mesh
