#pragma once

#include <functional>
#include <set>
#include <string>

namespace pdfe::io
{
  /**
   * What pdfe wrote in an output folder: `FOLDER/.pdfe-manifest` lists, one a
   * line and relative to the folder, every file a pdfe run wrote there (a
   * listed file's temporary "NAME.tmp" with it). While a Manifest is open,
   * write_atomically() and note_written() list a file in its folder before
   * the file is made, each time rewriting the list whole (write, rename): a
   * run that is killed leaves every file it made listed. A new run removes
   * what the list names and nothing else; a file at one of pdfe's names that
   * the list does not name is the user's, and the folder is refused
   * (doc/theory.md §13, "The output folder"). One Manifest is open at a time
   * in a process (the writer's, under MPI).
   */
  class Manifest
  {
  public:
    /// Whether a path relative to the output folder is one pdfe may write (a folder it writes into: "NAME/").
    using Names = std::function<bool(const std::string &)>;

    /// The name of the list in an output folder.
    static constexpr const char *file_name = ".pdfe-manifest";

    /**
     * Throws InputError when @p folder (which need not exist) holds a file
     * at one of pdfe's @p names that its list does not name: pdfe would
     * overwrite a file it did not write. Reads, writes nothing.
     */
    static void
    check_folder(const std::string &folder, const Names &names);

    /**
     * Opens the list of the existing @p folder (none: empty), after
     * check_folder(); from now on the files written in @p folder are listed.
     */
    Manifest(const std::string &folder, Names names);
    /// Stops listing; the list stays in the folder.
    ~Manifest();
    Manifest(const Manifest &) = delete;
    Manifest &
    operator=(const Manifest &) = delete;

    /// A new run: removes the listed files (with their ".tmp") and the folders they leave empty; empties the list.
    void
    remove_listed();
    /**
     * A restart into this folder from @p other: the files the list of
     * @p other names are copied here (each listed first, then written whole),
     * so that the run goes on with the frames and maps it has so far.
     */
    void
    copy_listed_files_of(const std::string &other);
    /**
     * Lists @p path (relative to the folder) before it is written. Throws
     * std::runtime_error if a file is there that the list does not name (it
     * is not pdfe's), std::logic_error if it is not one of pdfe's names.
     */
    void
    add(const std::string &path);
    /// The listed files, relative to the folder.
    const std::set<std::string> &
    files() const;
    /// The output folder (absolute).
    const std::string &
    directory() const;

  private:
    std::string           folder;
    Names                 names;
    std::set<std::string> listed;

    void
    write_list() const;
  };

  /// Lists the file @p path in the open Manifest (Manifest::add) if it lies in that manifest's folder; else nothing.
  void
  note_written(const std::string &path);
} // namespace pdfe::io
