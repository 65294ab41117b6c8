#include <pdfe/base/exceptions.h>
#include <pdfe/io/manifest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <vector>

namespace pdfe::io
{
  namespace fs = std::filesystem;

  namespace
  {
    /// The open manifest (at most one) and what guards it.
    std::recursive_mutex registry_mutex;
    Manifest            *open_manifest = nullptr;

    const std::string temporary = ".tmp";

    /// @p folder absolute and normalised, without a trailing '/'.
    fs::path
    normal_folder(const std::string &folder)
    {
      fs::path p = fs::absolute(fs::path(folder)).lexically_normal();
      return p.has_filename() ? p : p.parent_path();
    }

    /// A path inside the folder: relative, without "." or "..".
    bool
    inside(const fs::path &relative)
    {
      if (relative.empty() || relative.is_absolute())
        return false;
      for (const auto &part : relative)
        if (part == "." || part == ".." || part.empty())
          return false;
      return true;
    }

    /// The list in @p folder (none: empty); lines that do not name a path inside the folder are passed over.
    std::set<std::string>
    read_list(const fs::path &folder)
    {
      std::set<std::string> listed;
      std::ifstream         in(folder / Manifest::file_name);
      for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] != '#' && inside(fs::path(line)))
          listed.insert(line);
      return listed;
    }

    bool
    is_listed(const std::set<std::string> &listed, const std::string &relative)
    {
      if (listed.count(relative) > 0)
        return true;
      const auto n = temporary.size();
      return relative.size() > n && relative.compare(relative.size() - n, n, temporary) == 0 &&
             listed.count(relative.substr(0, relative.size() - n)) > 0;
    }

    /// The files under @p folder / @p prefix at one of pdfe's names.
    void
    find_files(const fs::path &folder, const std::string &prefix, const Manifest::Names &names,
               std::vector<std::string> &found)
    {
      std::error_code ec;
      for (fs::directory_iterator it(folder / prefix, ec), end; !ec && it != end; it.increment(ec))
        {
          const std::string relative = prefix + it->path().filename().string();
          std::error_code   status_error;
          if (fs::is_directory(it->symlink_status(status_error)))
            {
              if (names(relative + "/"))
                find_files(folder, relative + "/", names, found);
            }
          else if (names(relative))
            found.push_back(relative);
        }
    }
  } // namespace

  void
  Manifest::check_folder(const std::string &folder, const Names &names)
  {
    const fs::path  p = normal_folder(folder);
    std::error_code ec;
    if (!fs::is_directory(p, ec))
      return;
    // the files first, then the list: a run writing there lists a file before it makes it
    std::vector<std::string> found;
    find_files(p, "", names, found);
    const auto listed = read_list(p);
    for (const auto &relative : found)
      if (!is_listed(listed, relative))
        throw InputError("output directory '" + p.string() + "' holds '" + relative +
                         "', which no pdfe run wrote there (its " + file_name +
                         " does not list it) and pdfe would overwrite: move it away, or choose another output folder");
  }

  Manifest::Manifest(const std::string &folder_, Names names_)
    : folder(normal_folder(folder_).string())
    , names(std::move(names_))
  {
    check_folder(folder, names);
    listed = read_list(folder);
    const std::lock_guard<std::recursive_mutex> lock(registry_mutex);
    if (open_manifest != nullptr)
      throw std::logic_error("io::Manifest: another manifest is open");
    open_manifest = this;
  }

  Manifest::~Manifest()
  {
    const std::lock_guard<std::recursive_mutex> lock(registry_mutex);
    if (open_manifest == this)
      open_manifest = nullptr;
  }

  void
  Manifest::remove_listed()
  {
    const std::lock_guard<std::recursive_mutex> lock(registry_mutex);
    std::set<fs::path, std::greater<>>          folders; // the deepest first
    for (const auto &relative : listed)
      {
        // (only pdfe's names: a list edited by hand removes nothing else)
        if (!names(relative))
          continue;
        std::error_code ec;
        fs::remove(fs::path(folder) / relative, ec);
        fs::remove(fs::path(folder) / (relative + temporary), ec);
        for (auto parent = fs::path(relative).parent_path(); !parent.empty(); parent = parent.parent_path())
          folders.insert(parent);
      }
    for (const auto &f : folders)
      {
        std::error_code ec;
        if (names(f.string() + "/") && fs::is_empty(fs::path(folder) / f, ec) && !ec)
          fs::remove(fs::path(folder) / f, ec);
      }
    listed.clear();
    write_list();
  }

  void
  Manifest::copy_listed_files_of(const std::string &other)
  {
    const fs::path source = normal_folder(other);
    for (const auto &relative : read_list(source))
      {
        std::error_code ec;
        if (!names(relative) || !fs::is_regular_file(source / relative, ec))
          continue;
        const fs::path target = fs::path(folder) / relative;
        add(relative);
        fs::create_directories(target.parent_path(), ec);
        const fs::path partial = target.string() + temporary;
        if (!fs::copy_file(source / relative, partial, fs::copy_options::overwrite_existing, ec) ||
            std::rename(partial.c_str(), target.c_str()) != 0)
          {
            fs::remove(partial, ec);
            throw std::runtime_error("cannot copy '" + (source / relative).string() + "' to '" + target.string() + "'");
          }
      }
  }

  void
  Manifest::add(const std::string &relative)
  {
    const std::lock_guard<std::recursive_mutex> lock(registry_mutex);
    if (listed.count(relative) > 0)
      return;
    if (!names(relative))
      throw std::logic_error("pdfe writes '" + relative + "' in its output folder, which is not one of its names");
    std::error_code ec;
    if (fs::exists(fs::symlink_status(fs::path(folder) / relative, ec)))
      throw std::runtime_error("'" + folder + "/" + relative + "' is not pdfe's (" + file_name +
                               " does not list it): pdfe does not overwrite it");
    listed.insert(relative);
    write_list();
  }

  const std::set<std::string> &
  Manifest::files() const
  {
    return listed;
  }

  const std::string &
  Manifest::directory() const
  {
    return folder;
  }

  void
  Manifest::write_list() const
  {
    const std::string path = folder + "/" + file_name, partial = path + temporary;
    {
      std::ofstream out(partial, std::ios::binary);
      out << "# the files pdfe wrote in this folder: a new run removes these and nothing else\n";
      for (const auto &relative : listed)
        out << relative << '\n';
      out.flush();
      if (!out)
        {
          std::remove(partial.c_str());
          throw std::runtime_error("cannot write '" + partial + "'");
        }
    }
    if (std::rename(partial.c_str(), path.c_str()) != 0)
      {
        std::remove(partial.c_str());
        throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
      }
  }

  void
  note_written(const std::string &path)
  {
    const std::lock_guard<std::recursive_mutex> lock(registry_mutex);
    if (open_manifest == nullptr)
      return;
    const fs::path relative =
      fs::absolute(fs::path(path)).lexically_normal().lexically_relative(open_manifest->directory());
    if (inside(relative))
      open_manifest->add(relative.string());
  }
} // namespace pdfe::io
