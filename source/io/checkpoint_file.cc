#include <pdfe/base/exceptions.h>
#include <pdfe/io/checkpoint_file.h>
#include <pdfe/io/manifest.h>

#include <hdf5.h>

#include <array>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace pdfe::io
{
  namespace
  {
    /// The header: HDF5's user block, which it neither reads nor writes.
    constexpr std::size_t header_size = 512;

    /// HDF5's automatic error printing off while it lives (a failure is reported in one line).
    class QuietHdf5
    {
    public:
      QuietHdf5()
      {
        H5Eget_auto2(H5E_DEFAULT, &function, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      }
      ~QuietHdf5()
      {
        H5Eset_auto2(H5E_DEFAULT, function, data);
      }
      QuietHdf5(const QuietHdf5 &) = delete;
      QuietHdf5 &
      operator=(const QuietHdf5 &) = delete;

    private:
      H5E_auto2_t function = nullptr;
      void       *data     = nullptr;
    };

    /// An HDF5 identifier, closed at the end of its scope.
    class Handle
    {
    public:
      Handle(const hid_t id_, herr_t (*close_)(hid_t), const char *what)
        : id(id_)
        , close(close_)
      {
        if (id < 0)
          throw std::runtime_error(std::string("HDF5: ") + what + " failed");
      }
      ~Handle()
      {
        if (id >= 0)
          close(id);
      }
      Handle(const Handle &) = delete;
      Handle &
      operator=(const Handle &) = delete;
      /// Closes now, reporting a failure (a write that reaches the disk at the close).
      void
      close_now(const char *what)
      {
        const hid_t i = id;
        id            = -1;
        if (close(i) < 0)
          throw std::runtime_error(std::string("HDF5: ") + what + " failed");
      }
      hid_t id;

    private:
      herr_t (*close)(hid_t);
    };

    void
    check(const herr_t status, const char *what)
    {
      if (status < 0)
        throw std::runtime_error(std::string("HDF5: ") + what + " failed");
    }

    void
    write_dataset(const hid_t file, const hid_t properties, const std::string &name, const hid_t file_type,
                  const hid_t memory_type, const void *values, const std::size_t n)
    {
      const hsize_t dims = n;
      const Handle  space(H5Screate_simple(1, &dims, nullptr), H5Sclose, "H5Screate_simple");
      const Handle  set(H5Dcreate2(file, name.c_str(), file_type, space.id, H5P_DEFAULT, properties, H5P_DEFAULT),
                        H5Dclose, "H5Dcreate2");
      if (n > 0)
        check(H5Dwrite(set.id, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), "H5Dwrite");
    }

    /// The header of a file of @p bytes whose bytes after the header hash to @p hash: its text ends with its own hash.
    std::string
    header_text(const std::string &format, const std::uint64_t bytes, const std::uint64_t hash)
    {
      char text[160];
      std::snprintf(text, sizeof text, "%s\nbytes %" PRIu64 "\nfnv-1a-64 %016" PRIx64 "\n", format.c_str(), bytes,
                    hash);
      std::string header = text;
      std::snprintf(text, sizeof text, "header fnv-1a-64 %016" PRIx64 "\n", fnv1a_64(header.data(), header.size()));
      return header + text;
    }

    /// The hash of bytes [header_size, end) of @p in.
    std::uint64_t
    hash_after_header(std::istream &in, const std::uint64_t end)
    {
      std::uint64_t             hash = fnv1a_64(nullptr, 0);
      std::array<char, 1 << 16> buffer;
      in.clear();
      in.seekg(header_size);
      for (std::uint64_t left = end - header_size; left > 0 && in;)
        {
          in.read(buffer.data(), static_cast<std::streamsize>(std::min<std::uint64_t>(buffer.size(), left)));
          hash = fnv1a_64(buffer.data(), static_cast<std::size_t>(in.gcount()), hash);
          left -= static_cast<std::uint64_t>(in.gcount());
        }
      return hash;
    }

    /// Writes the header into the user block of the closed HDF5 file @p path.
    void
    seal(const std::string &path, const std::string &format)
    {
      std::fstream file(path, std::ios::in | std::ios::out | std::ios::binary);
      file.seekg(0, std::ios::end);
      const auto bytes = static_cast<std::uint64_t>(file.tellg());
      if (!file || bytes < header_size)
        throw std::runtime_error("cannot read '" + path + "' back");
      std::string header = header_text(format, bytes, hash_after_header(file, bytes));
      header.resize(header_size, '\0');
      file.clear();
      file.seekp(0);
      file.write(header.data(), static_cast<std::streamsize>(header.size()));
      file.flush();
      if (!file)
        throw std::runtime_error("cannot write the header of '" + path + "'");
    }

    /// The cause when the header @p text (the first bytes of a file of @p size bytes) is not one of @p format.
    std::string
    header_problem(const std::string &text, const std::uintmax_t size, const std::string &format, std::uint64_t &bytes,
                   std::uint64_t &hash)
    {
      static const char hdf5_signature[] = "\x89HDF\r\n\x1a\n";
      if (text.compare(0, 8, hdf5_signature, 8) == 0)
        return "is a checkpoint of an earlier pdfe (without the header of '" + format +
               "'): continue it with the pdfe that wrote it";
      const std::string first = text.substr(0, text.find('\n'));
      if (text.rfind("pdfe checkpoint", 0) != 0)
        return size < header_size && std::string(format).rfind(text.substr(0, text.find('\0')), 0) == 0 ?
                 "is truncated: " + std::to_string(size) + " bytes, less than its header" :
                 "is not a pdfe checkpoint (it does not start with '" + format + "')";
      char          format_line[64] = {};
      std::uint64_t header_hash     = 0;
      const int     n =
        std::sscanf(text.c_str(), "%63[^\n]\nbytes %" SCNu64 "\nfnv-1a-64 %" SCNx64 "\nheader fnv-1a-64 %" SCNx64,
                    format_line, &bytes, &hash, &header_hash);
      std::string expected = n == 4 ? header_text(format_line, bytes, hash) : "";
      if (n != 4 || text.compare(0, expected.size(), expected) != 0 || bytes < header_size)
        return size < header_size ? "is truncated: " + std::to_string(size) + " bytes, less than its header" :
                                    "is damaged: its header does not match its own checksum";
      expected.resize(header_size, '\0');
      if (size >= header_size && text != expected)
        return "is damaged: its header does not match its own checksum";
      if (first != format)
        return "is a checkpoint of another pdfe ('" + first + "'; this pdfe reads '" + format + "')";
      if (size < bytes)
        return "is truncated: " + std::to_string(size) + " of its " + std::to_string(bytes) + " bytes";
      if (size > bytes)
        return "is damaged: " + std::to_string(size) + " bytes, not the " + std::to_string(bytes) +
               " it was written with";
      return "";
    }

    /// What H5Literate gathers: the data, or the first dataset that could not be read.
    struct Gathered
    {
      CheckpointData data;
      std::string    problem;
    };

    template <typename T>
    void
    read_dataset(const hid_t set, const hid_t memory_type, const hsize_t n, T &values)
    {
      values.resize(n);
      if (n > 0)
        check(H5Dread(set, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "H5Dread");
    }

    herr_t
    gather(const hid_t group, const char *name, const H5L_info_t *, void *gathered)
    {
      auto &g = *static_cast<Gathered *>(gathered);
      try
        {
          const Handle set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose, "H5Dopen2");
          const Handle space(H5Dget_space(set.id), H5Sclose, "H5Dget_space");
          const Handle type(H5Dget_type(set.id), H5Tclose, "H5Dget_type");
          hsize_t      n = 0;
          if (H5Sget_simple_extent_ndims(space.id) != 1 || H5Sget_simple_extent_dims(space.id, &n, nullptr) != 1)
            throw std::runtime_error("not one-dimensional");
          const H5T_class_t kind = H5Tget_class(type.id);
          const std::size_t size = H5Tget_size(type.id);
          if (kind == H5T_FLOAT && size == 8)
            read_dataset(set.id, H5T_NATIVE_DOUBLE, n, g.data.reals[name]);
          else if (kind == H5T_INTEGER && size == 4 && H5Tget_sign(type.id) == H5T_SGN_NONE)
            read_dataset(set.id, H5T_NATIVE_UINT, n, g.data.counts[name]);
          else if (kind == H5T_INTEGER && size == 1)
            read_dataset(set.id, H5T_NATIVE_CHAR, n, g.data.texts[name]);
          else
            throw std::runtime_error("of another type");
          return 0;
        }
      catch (const std::exception &e)
        {
          g.problem = "its dataset '" + std::string(name) + "' cannot be read (" + e.what() + ")";
          return -1;
        }
    }
  } // namespace

  std::uint64_t
  fnv1a_64(const void *data, const std::size_t size, std::uint64_t hash)
  {
    const auto *bytes = static_cast<const unsigned char *>(data);
    for (std::size_t k = 0; k < size; ++k)
      hash = (hash ^ bytes[k]) * 1099511628211ull;
    return hash;
  }

  void
  write_checkpoint_file(const std::string &path, const std::string &format, const CheckpointData &data)
  {
    note_written(path); // in the output folder's manifest, before it is made
    const std::string partial = path + ".tmp";
    try
      {
        const QuietHdf5 quiet;
        {
          // no time stamps: the same data, the same bytes
          const Handle file_properties(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "H5Pcreate");
          check(H5Pset_userblock(file_properties.id, header_size), "H5Pset_userblock");
          check(H5Pset_obj_track_times(file_properties.id, false), "H5Pset_obj_track_times");
          Handle       file(H5Fcreate(partial.c_str(), H5F_ACC_TRUNC, file_properties.id, H5P_DEFAULT), H5Fclose,
                            "H5Fcreate");
          const Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "H5Pcreate");
          check(H5Pset_obj_track_times(properties.id, false), "H5Pset_obj_track_times");
          for (const auto &[name, v] : data.reals)
            write_dataset(file.id, properties.id, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size());
          for (const auto &[name, v] : data.counts)
            write_dataset(file.id, properties.id, name, H5T_STD_U32LE, H5T_NATIVE_UINT, v.data(), v.size());
          for (const auto &[name, v] : data.texts)
            write_dataset(file.id, properties.id, name, H5T_STD_U8LE, H5T_NATIVE_CHAR, v.data(), v.size());
          file.close_now("H5Fclose");
        }
        seal(partial, format);
      }
    catch (const std::exception &e)
      {
        std::remove(partial.c_str());
        throw std::runtime_error("writing '" + partial + "': " + e.what());
      }
    if (std::rename(partial.c_str(), path.c_str()) != 0)
      {
        std::remove(partial.c_str());
        throw std::runtime_error("cannot rename '" + partial + "' to '" + path + "'");
      }
  }

  CheckpointData
  read_checkpoint_file(const std::string &path, const std::string &format)
  {
    const auto      fail = [&](const std::string &why) { throw InputError(path + ": " + why); };
    std::error_code ec;
    const auto      size = std::filesystem::file_size(path, ec);
    std::ifstream   in(path, std::ios::binary);
    if (ec || !in)
      fail("cannot be read" + (ec ? " (" + ec.message() + ")" : std::string()));
    if (size == 0)
      fail("is empty (0 bytes): not a checkpoint");
    std::string header(header_size, '\0');
    in.read(header.data(), header_size);
    header.resize(static_cast<std::size_t>(in.gcount()));
    std::uint64_t bytes = 0, hash = 0;
    if (const auto problem = header_problem(header, size, format, bytes, hash); !problem.empty())
      fail(problem);
    if (hash_after_header(in, bytes) != hash)
      fail("is damaged: its bytes do not match the checksum it was written with");
    in.close();

    // checked whole: HDF5 reads it (read-only, which leaves the file as it is)
    const QuietHdf5 quiet;
    Gathered        gathered;
    try
      {
        const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "H5Fopen");
        if (H5Literate(file.id, H5_INDEX_NAME, H5_ITER_INC, nullptr, gather, &gathered) < 0 && gathered.problem.empty())
          gathered.problem = "HDF5 cannot list its datasets";
      }
    catch (const std::exception &e)
      {
        gathered.problem = std::string("HDF5 cannot read it (") + e.what() + ")";
      }
    if (!gathered.problem.empty())
      fail(gathered.problem);
    return gathered.data;
  }
} // namespace pdfe::io
