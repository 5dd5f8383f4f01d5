#include "support/paths.hpp"

#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

namespace framesim::testing {

std::filesystem::path source_dir() {
  return FRAMESIM_SOURCE_DIR;
}

std::string cli_path() {
#ifdef FRAMESIM_CLI
  return FRAMESIM_CLI;
#else
  return {};
#endif
}

std::string viewer_path() {
#ifdef FRAMESIM_VIEW
  return FRAMESIM_VIEW;
#else
  return {};
#endif
}

std::filesystem::path fresh_temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "framesim";
  for (char& c : name)
    if (c == '/')
      c = '_';
  const auto dir = std::filesystem::temp_directory_path() / "framesim_tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace framesim::testing
