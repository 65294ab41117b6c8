#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace pdfe::io
{
  /**
   * Writes @p path whole or not at all: `write` fills a stream that goes to
   * "path.tmp", which is renamed to @p path only when complete. Throws
   * std::runtime_error naming the file on failure, or passes on what `write`
   * throws; either way no "path.tmp" is left. In an output folder the file
   * is first listed in its manifest (io::note_written).
   */
  void
  write_atomically(const std::string &path, const std::function<void(std::ostream &)> &write);

  /**
   * Checks, without creating anything, that @p directory exists and is a
   * writable folder, or could be created (its nearest existing ancestor is a
   * writable folder). Throws InputError naming the folder and @p origin.
   */
  void
  check_output_directory(const std::string &directory, const std::string &origin);

  /// Creates @p directory and its parents.
  void
  create_directory(const std::string &directory);

  /// Whether @p path is a whole PNG file: its signature first and its IEND chunk last (a full disk cuts it short).
  bool
  is_complete_png(const std::string &path);

  /// The absolute, normalised form of @p path (relative to the working folder).
  std::string
  absolute_path(const std::string &path);
} // namespace pdfe::io
