// Result files never go through a symbolic link: OutputStream refuses a link at its name (O_NOFOLLOW), AtomicFile
// removes a link planted at its temporary name and replaces a link at its final name instead of writing through
// it, and the folders a run creates must lie inside its output folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>

#include "framesim/core/error.hpp"
#include "framesim/io/atomic_file.hpp"
#include "framesim/io/output_stream.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

TEST(OutputStream, WritesTruncatesAndAppends) {
  const auto dir = testing::fresh_temp_dir();
  const auto file = dir / "a.txt";
  {
    io::OutputStream out(file, io::OutputStream::Mode::TRUNCATE);
    out << "one\n";
    EXPECT_TRUE(out.close());
  }
  {
    io::OutputStream out(file, io::OutputStream::Mode::APPEND);
    out << "two\n";
  }
  EXPECT_EQ(testing::read_file(file), "one\ntwo\n");
  {
    io::OutputStream out(file, io::OutputStream::Mode::TRUNCATE);
    out << "three\n";
  }
  EXPECT_EQ(testing::read_file(file), "three\n");
  EXPECT_THROW(io::OutputStream(file, io::OutputStream::Mode::CREATE_NEW), InputError); // exists
  EXPECT_THROW(io::OutputStream(dir / "missing" / "b.txt", io::OutputStream::Mode::TRUNCATE), InputError);
}

TEST(OutputStream, CreatesFilesWithTheUsersPermissions) {
  const auto dir = testing::fresh_temp_dir();
  const mode_t old = ::umask(027);
  { io::OutputStream out(dir / "p.txt", io::OutputStream::Mode::TRUNCATE); }
  ::umask(old);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "p.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640U);
}

TEST(OutputStream, ALinkAtItsNameIsRefusedNotFollowed) {
  const auto dir = testing::fresh_temp_dir();
  const auto target = dir / "elsewhere.txt";
  testing::write_file(target, "precious\n");
  std::filesystem::create_symlink(target, dir / "probes.csv");
  for (const auto mode : {io::OutputStream::Mode::TRUNCATE, io::OutputStream::Mode::APPEND}) {
    try {
      io::OutputStream out(dir / "probes.csv", mode);
      ADD_FAILURE() << "opened a symbolic link";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("is a symbolic link"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("probes.csv"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(testing::read_file(target), "precious\n");
}

TEST(AtomicFile, ReplacesALinkAtItsNameAndIgnoresOneAtItsTemporaryName) {
  const auto dir = testing::fresh_temp_dir();
  const auto target = dir / "elsewhere.txt";
  testing::write_file(target, "precious\n");
  const auto file = dir / "stats.json";
  std::filesystem::create_symlink(target, file);
  std::filesystem::create_symlink(target, io::AtomicFile::temporary_path(file));
  {
    io::AtomicFile out(file);
    out.stream() << "{}\n";
    out.commit();
  }
  EXPECT_FALSE(std::filesystem::is_symlink(std::filesystem::symlink_status(file)));
  EXPECT_EQ(testing::read_file(file), "{}\n");
  EXPECT_EQ(testing::read_file(target), "precious\n");
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(io::AtomicFile::temporary_path(file))));
}

TEST(RequireInside, FoldersOfTheResultsStayInsideTheOutputFolder) {
  const auto root = testing::fresh_temp_dir() / "out";
  const auto outside = root.parent_path() / "outside";
  std::filesystem::create_directories(root / "real");
  std::filesystem::create_directories(outside);
  EXPECT_NO_THROW(io::require_inside(root, root / "surface")); // not there yet
  EXPECT_NO_THROW(io::require_inside(root, root / "real"));
  std::filesystem::create_directory_symlink(root / "real", root / "inner_link");
  EXPECT_NO_THROW(io::require_inside(root, root / "inner_link"));
  std::filesystem::create_directory_symlink(outside, root / "surface");
  try {
    io::require_inside(root, root / "surface");
    ADD_FAILURE() << "a link out of the output folder was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the output folder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::require_inside(root, root / ".." / "x"), InputError);
  EXPECT_THROW(io::require_inside(root, root), InputError);
}

} // namespace
} // namespace framesim
