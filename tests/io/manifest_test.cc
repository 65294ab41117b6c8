// What pdfe wrote in an output folder (io/manifest.h) and the sealed
// checkpoint file (io/checkpoint_file.h): a rerun removes only what a run
// listed, and a checkpoint that is not whole names why.
#include <pdfe/base/exceptions.h>
#include <pdfe/io/checkpoint_file.h>
#include <pdfe/io/files.h>
#include <pdfe/io/manifest.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace
{
  namespace fs = std::filesystem;

  fs::path
  fresh_folder(const std::string &name)
  {
    const fs::path folder = fs::absolute("io_manifest_" + name);
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder;
  }

  void
  write(const fs::path &path, const std::string &text)
  {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
  }

  std::string
  read(const fs::path &path)
  {
    std::ifstream      in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /// pdfe's names in these tests: "out_*" files, and the folder "sub/" with "sub/out_*".
  bool
  ours(const std::string &name)
  {
    return name == "sub/" || name.rfind("out_", 0) == 0 || name.rfind("sub/out_", 0) == 0;
  }

  /// The message of the InputError that @p f throws ("" if none).
  template <typename F>
  std::string
  input_error(const F &f)
  {
    try
      {
        f();
      }
    catch (const pdfe::InputError &e)
      {
        return e.what();
      }
    return "";
  }
} // namespace

TEST(Manifest, ListsWhatIsWrittenAndARerunRemovesOnlyThat)
{
  const fs::path folder = fresh_folder("rerun");
  write(folder / "notes.txt", "mine");
  write(folder / "sub/photo.jpg", "mine");
  {
    pdfe::io::Manifest manifest(folder.string(), ours);
    pdfe::io::write_atomically((folder / "out_a.csv").string(), [](std::ostream &o) { o << 1; });
    pdfe::io::note_written((folder / "sub/out_b.vtu").string());
    write(folder / "sub/out_b.vtu", "2");
    pdfe::io::write_atomically((folder.parent_path() / "elsewhere.txt").string(), [](std::ostream &o) { o << 3; });
    EXPECT_EQ(manifest.files(), (std::set<std::string>{"out_a.csv", "sub/out_b.vtu"}));
    // (a name that is not pdfe's is a bug of pdfe's, never written)
    EXPECT_THROW(manifest.add("notes2.txt"), std::logic_error);
  }
  EXPECT_EQ(
    read(folder / pdfe::io::Manifest::file_name),
    "# the files pdfe wrote in this folder: a new run removes these and nothing else\nout_a.csv\nsub/out_b.vtu\n");
  // a hand-edited list names the user's files: they are not pdfe's names, and stay
  std::ofstream(folder / pdfe::io::Manifest::file_name, std::ios::app) << "notes.txt\nsub/photo.jpg\n../x\n";
  {
    pdfe::io::Manifest manifest(folder.string(), ours);
    manifest.remove_listed();
    EXPECT_TRUE(manifest.files().empty());
  }
  EXPECT_FALSE(fs::exists(folder / "out_a.csv"));
  EXPECT_FALSE(fs::exists(folder / "sub/out_b.vtu"));
  EXPECT_EQ(read(folder / "notes.txt"), "mine");
  EXPECT_EQ(read(folder / "sub/photo.jpg"), "mine");
  fs::remove_all(folder);
  fs::remove(folder.parent_path() / "elsewhere.txt");
}

TEST(Manifest, RefusesAFileOfTheUsersAtOneOfPdfesNames)
{
  const fs::path folder = fresh_folder("refuse");
  write(folder / "sub/out_c.vtu", "mine");
  const std::string message = input_error([&] { pdfe::io::Manifest::check_folder(folder.string(), ours); });
  EXPECT_NE(message.find("holds 'sub/out_c.vtu', which no pdfe run wrote there"), std::string::npos) << message;
  EXPECT_NE(input_error([&] { pdfe::io::Manifest m(folder.string(), ours); }), "");
  EXPECT_EQ(read(folder / "sub/out_c.vtu"), "mine");
  EXPECT_FALSE(fs::exists(folder / pdfe::io::Manifest::file_name));
  // no folder, or one of the user's other files only: nothing to refuse
  EXPECT_EQ(input_error([&] { pdfe::io::Manifest::check_folder((folder / "none").string(), ours); }), "");
  fs::remove(folder / "sub/out_c.vtu");
  write(folder / "sub/notes.txt", "mine");
  EXPECT_EQ(input_error([&] { pdfe::io::Manifest::check_folder(folder.string(), ours); }), "");
  fs::remove_all(folder);
}

TEST(Manifest, CopiesTheListedFilesOfAnotherFolder)
{
  const fs::path from = fresh_folder("copy_from"), to = fresh_folder("copy_to");
  fs::create_directories(from / "sub");
  {
    pdfe::io::Manifest manifest(from.string(), ours);
    pdfe::io::write_atomically((from / "sub/out_frame.vtu").string(), [](std::ostream &o) { o << "frame"; });
  }
  write(from / "out_unlisted.csv", "?");
  {
    pdfe::io::Manifest manifest(to.string(), ours);
    manifest.copy_listed_files_of(from.string());
    EXPECT_EQ(manifest.files(), (std::set<std::string>{"sub/out_frame.vtu"}));
  }
  EXPECT_EQ(read(to / "sub/out_frame.vtu"), "frame");
  EXPECT_FALSE(fs::exists(to / "out_unlisted.csv"));
  EXPECT_EQ(read(from / "sub/out_frame.vtu"), "frame");
  fs::remove_all(from);
  fs::remove_all(to);
}

TEST(CheckpointFile, ReadsWhatItWroteAndNamesWhyNot)
{
  const fs::path           folder = fresh_folder("checkpoint");
  const std::string        path = (folder / "c.h5").string(), format = "pdfe checkpoint 5";
  pdfe::io::CheckpointData d;
  d.reals["u"]     = {1.5, -2, 1e-300};
  d.reals["none"]  = {};
  d.counts["n"]    = {7, 4294967295u};
  d.texts["scene"] = "Material/Young's modulus = 30e9\n";
  pdfe::io::write_checkpoint_file(path, format, d);
  const auto back = pdfe::io::read_checkpoint_file(path, format);
  EXPECT_EQ(back.reals, d.reals);
  EXPECT_EQ(back.counts, d.counts);
  EXPECT_EQ(back.texts, d.texts);
  // the same data, the same bytes
  const std::string bytes = read(path);
  pdfe::io::write_checkpoint_file(path, format, d);
  EXPECT_EQ(read(path), bytes);

  const auto why = [&](const std::string &content, const std::string &as = "pdfe checkpoint 5") {
    write(folder / "bad.h5", content);
    return input_error([&] { pdfe::io::read_checkpoint_file((folder / "bad.h5").string(), as); });
  };
  const std::string n = std::to_string(bytes.size());
  EXPECT_EQ(why(""), (folder / "bad.h5").string() + ": is empty (0 bytes): not a checkpoint");
  EXPECT_NE(why(bytes.substr(0, 3000)).find("is truncated: 3000 of its " + n + " bytes"), std::string::npos);
  EXPECT_NE(why(bytes.substr(0, 10)).find("is truncated: 10 bytes, less than its header"), std::string::npos);
  EXPECT_NE(why(bytes + "x").find("is damaged: " + std::to_string(bytes.size() + 1) + " bytes, not the " + n),
            std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() - 100] ^= 4;
  EXPECT_NE(why(flipped).find("is damaged: its bytes do not match the checksum it was written with"),
            std::string::npos);
  flipped = bytes;
  flipped[400] ^= 1; // the header's padding
  EXPECT_NE(why(flipped).find("is damaged: its header does not match its own checksum"), std::string::npos);
  EXPECT_NE(why("set Name = x\n").find("is not a pdfe checkpoint"), std::string::npos);
  EXPECT_NE(why(bytes.substr(512)).find("is a checkpoint of an earlier pdfe"), std::string::npos);
  EXPECT_NE(why(bytes, "pdfe checkpoint 6").find("is a checkpoint of another pdfe ('pdfe checkpoint 5'"),
            std::string::npos);
  fs::remove_all(folder);
}
