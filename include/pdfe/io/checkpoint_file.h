#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace pdfe::io
{
  /// Named one-dimensional arrays: what a checkpoint file holds.
  struct CheckpointData
  {
    std::map<std::string, std::vector<double>>       reals;  ///< float64 datasets
    std::map<std::string, std::vector<unsigned int>> counts; ///< uint32 datasets
    std::map<std::string, std::string>               texts;  ///< uint8 datasets
  };

  /// The 64-bit FNV-1a hash of @p size bytes at @p data, continuing from @p hash.
  std::uint64_t
  fnv1a_64(const void *data, std::size_t size, std::uint64_t hash = 14695981039346656037ull);

  /**
   * Writes @p data to @p path whole or not at all (through "path.tmp"): an
   * HDF5 file, one dataset per array, behind a 512-byte header (HDF5's user
   * block) with @p format, the file's size and the FNV-1a-64 checksum of
   * every byte after the header (doc/theory.md §13, "Checkpoint and
   * restart"). The same data give the same bytes. Throws std::runtime_error.
   */
  void
  write_checkpoint_file(const std::string &path, const std::string &format, const CheckpointData &data);

  /**
   * Reads what write_checkpoint_file() wrote. The header, the size and the
   * checksum are checked before HDF5 reads a byte, and HDF5 prints nothing:
   * an empty, truncated, damaged or foreign file, or one of another
   * @p format, throws InputError with one line naming @p path and the cause.
   */
  CheckpointData
  read_checkpoint_file(const std::string &path, const std::string &format);
} // namespace pdfe::io
