#include <pdfe/postprocess/interface.h>

#include <algorithm>

namespace pdfe::postprocess
{
  void
  Interface::write_files(const io::Table &, const State &, const std::string &, std::ostream &) const
  {}

  std::vector<std::unique_ptr<Interface>>
  make_postprocessors(const Context &context)
  {
    std::vector<std::unique_ptr<Interface>> list;
    for (const auto &entry : PostprocessorRegistry::entries())
      if (auto p = entry.create(context); p->needed())
        list.push_back(std::move(p));
    return list;
  }

  unsigned int
  column_number(const io::Table &history, const std::string &name)
  {
    const auto &c = history.columns;
    return static_cast<unsigned int>(std::find(c.begin(), c.end(), name) - c.begin() + 1);
  }

  std::vector<double>
  column(const io::Table &history, const std::string &name)
  {
    const auto          it = std::find(history.columns.begin(), history.columns.end(), name);
    std::vector<double> values;
    if (it == history.columns.end())
      return values;
    const std::size_t c = it - history.columns.begin();
    for (const auto &row : history.rows)
      values.push_back(row[c]);
    return values;
  }
} // namespace pdfe::postprocess

PDFE_INSTANTIATE_REGISTRY(pdfe::Registry<pdfe::postprocess::Interface, const pdfe::postprocess::Context &>)
