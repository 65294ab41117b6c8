#include <pdfe/base/exceptions.h>
#include <pdfe/io/files.h>
#include <pdfe/io/manifest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace pdfe::io
{
  namespace fs = std::filesystem;

  void
  write_atomically(const std::string &path, const std::function<void(std::ostream &)> &write)
  {
    note_written(path); // in the output folder's manifest, before it is made
    const std::string temporary = path + ".tmp";
    {
      std::ofstream out(temporary, std::ios::binary);
      if (!out)
        throw std::runtime_error("cannot write '" + temporary + "'");
      try
        {
          write(out);
        }
      catch (...)
        {
          out.close();
          std::remove(temporary.c_str());
          throw;
        }
      out.flush();
      if (!out)
        {
          std::remove(temporary.c_str());
          throw std::runtime_error("writing '" + temporary + "' failed");
        }
    }
    if (std::rename(temporary.c_str(), path.c_str()) != 0)
      {
        std::remove(temporary.c_str());
        throw std::runtime_error("cannot rename '" + temporary + "' to '" + path + "'");
      }
  }

  bool
  is_complete_png(const std::string &path)
  {
    // the signature at the start and the IEND chunk (empty, fixed CRC) at the end
    static constexpr unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    static constexpr unsigned char end[12]      = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
    std::ifstream                  in(path, std::ios::binary);
    char                           head[8], tail[12];
    if (!in.read(head, 8) || !in.seekg(-12, std::ios::end) || !in.read(tail, 12))
      return false;
    return std::equal(head, head + 8, signature,
                      [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; }) &&
           std::equal(tail, tail + 12, end, [](char a, unsigned char b) { return static_cast<unsigned char>(a) == b; });
  }

  std::string
  absolute_path(const std::string &path)
  {
    return fs::absolute(fs::path(path)).lexically_normal().string();
  }

  namespace
  {
    void
    check_output_directory_once(const std::string &directory, const std::string &origin)
    {
      fs::path        p = fs::absolute(fs::path(directory)).lexically_normal();
      std::error_code ec;
      if (fs::exists(p, ec) && !fs::is_directory(p, ec))
        throw InputError(origin + ": output directory '" + p.string() + "' exists and is not a folder");
      fs::path existing = p;
      while (!fs::exists(existing, ec) && existing.has_parent_path() && existing != existing.parent_path())
        existing = existing.parent_path();
      if (!fs::is_directory(existing, ec) || access(existing.c_str(), W_OK | X_OK) != 0)
        throw InputError(origin + ": output directory '" + p.string() + "' cannot be written ('" + existing.string() +
                         "' is not a writable folder)");
      if (existing == p)
        return;
      // a writable ancestor does not promise a folder (/proc): try, and leave nothing
      fs::path first = p;
      while (first.parent_path() != existing)
        first = first.parent_path();
      // two runs may check the same folder at once: the other may have made it
      // (then it exists, and it is theirs to keep) or made and removed it
      // again between our two looks (then try once more)
      for (int attempt = 0;; ++attempt)
        {
          if (fs::create_directory(first, ec))
            {
              fs::remove(first, ec);
              return;
            }
          std::error_code exists;
          if (!ec && fs::is_directory(first, exists))
            return;
          if (ec || attempt == 100)
            throw InputError(origin + ": output directory '" + p.string() + "' cannot be created (" +
                             (ec ? ec.message() : std::string("it comes and goes")) + ")");
        }
    }
  } // namespace

  void
  check_output_directory(const std::string &directory, const std::string &origin)
  {
    // two runs may check the same new folder at once, each making and
    // removing it: what one sees can change between two of its looks, so a
    // failed check is tried again before it counts
    for (int attempt = 0;; ++attempt)
      try
        {
          check_output_directory_once(directory, origin);
          return;
        }
      catch (const InputError &)
        {
          if (attempt == 20)
            throw;
        }
  }

  void
  create_directory(const std::string &directory)
  {
    std::error_code ec;
    fs::create_directories(directory, ec);
    if (ec)
      throw std::runtime_error("cannot create '" + directory + "': " + ec.message());
  }
} // namespace pdfe::io
