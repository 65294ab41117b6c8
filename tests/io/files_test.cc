// Files are written whole or not at all (io/files.h), plots included.
#include <pdfe/io/files.h>
#include <pdfe/io/tables.h>

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>

namespace
{
  namespace fs = std::filesystem;

  /// A fresh folder for one test.
  std::string
  fresh_folder(const std::string &name)
  {
    const fs::path folder = fs::absolute("io_test_" + name);
    fs::remove_all(folder);
    fs::create_directories(folder);
    return folder.string();
  }

  void
  write_table(const std::string &csv)
  {
    pdfe::io::write_atomically(csv, [](std::ostream &out) {
      out << "x,y\n";
      for (int i = 0; i <= 20; ++i)
        out << i << "," << i * i << "\n";
    });
  }
} // namespace

TEST(WriteAtomically, ReplacesTheFileWhole)
{
  const auto folder = fresh_folder("whole");
  const auto path   = folder + "/a.txt";
  pdfe::io::write_atomically(path, [](std::ostream &out) { out << "first"; });
  pdfe::io::write_atomically(path, [](std::ostream &out) { out << "second"; });
  std::ifstream in(path);
  std::string   text;
  in >> text;
  EXPECT_EQ(text, "second");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(WriteAtomically, LeavesNothingWhenTheWriterThrows)
{
  const auto folder = fresh_folder("throws");
  const auto path   = folder + "/a.txt";
  pdfe::io::write_atomically(path, [](std::ostream &out) { out << "old"; });
  EXPECT_THROW(pdfe::io::write_atomically(path,
                                          [](std::ostream &out) {
                                            out << "half";
                                            throw std::runtime_error("the writer failed");
                                          }),
               std::runtime_error);
  std::ifstream in(path);
  std::string   text;
  in >> text;
  EXPECT_EQ(text, "old");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(IsCompletePng, TellsAWholePlotFromACutOne)
{
  const auto folder = fresh_folder("png");
  write_table(folder + "/t.csv");
  const std::string why =
    pdfe::io::plot_csv(folder + "/t.csv", folder + "/t.png", "title", "x", "y", {{1, 2, "y", "lines"}});
  if (why == "gnuplot was not found when pdfe was configured")
    GTEST_SKIP() << why;
  ASSERT_EQ(why, "");
  EXPECT_TRUE(pdfe::io::is_complete_png(folder + "/t.png"));
  EXPECT_FALSE(fs::exists(folder + "/t.png.tmp"));

  fs::copy_file(folder + "/t.png", folder + "/cut.png");
  fs::resize_file(folder + "/cut.png", fs::file_size(folder + "/t.png") - 100);
  EXPECT_FALSE(pdfe::io::is_complete_png(folder + "/cut.png"));
  EXPECT_FALSE(pdfe::io::is_complete_png(folder + "/t.csv"));
  EXPECT_FALSE(pdfe::io::is_complete_png(folder + "/missing.png"));
}

// A full disk, as a file-size limit that gnuplot inherits: its PNG is cut
// short; the plot is reported missing, and neither it nor a temporary stays.
TEST(PlotCsv, AFullDiskLeavesNoPlot)
{
  const auto folder = fresh_folder("full_disk");
  write_table(folder + "/t.csv");
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN); // write() fails with EFBIG instead
  rlimit     old_limit;
  getrlimit(RLIMIT_FSIZE, &old_limit);
  rlimit limit   = old_limit;
  limit.rlim_cur = 3000;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limit), 0);
  const std::string why =
    pdfe::io::plot_csv(folder + "/t.csv", folder + "/t.png", "title", "x", "y", {{1, 2, "y", "lines"}});
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  if (why == "gnuplot was not found when pdfe was configured")
    GTEST_SKIP() << why;
  EXPECT_NE(why, "");
  EXPECT_FALSE(fs::exists(folder + "/t.png"));
  EXPECT_FALSE(fs::exists(folder + "/t.png.tmp"));
}

// two runs that check the same new output folder at once: neither fails
// (before: "cannot be created (Success)" when the other had just made it)
TEST(Files, TwoChecksOfOneNewOutputFolderAtOnceBothPass)
{
  const std::string folder = "/tmp/pdfe_files_test_race_" + std::to_string(::getpid());
  std::atomic<int>  failures{0};
  for (int trial = 0; trial < 200; ++trial)
    {
      const auto check = [&] {
        try
          {
            pdfe::io::check_output_directory(folder, "test");
          }
        catch (const std::exception &)
          {
            ++failures;
          }
      };
      std::thread a(check), b(check);
      a.join();
      b.join();
      std::filesystem::remove(folder);
    }
  EXPECT_EQ(failures, 0);
}
