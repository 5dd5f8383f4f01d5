#pragma once
/// Paths tests need: the source tree, a fresh temporary directory per test.
#include <filesystem>
#include <string>

namespace framesim::testing {

/// The repository root (examples/, docs/ live there).
std::filesystem::path source_dir();
/// The framesim command-line tool of this build (empty when the build has no apps).
std::string cli_path();
/// The viewer framesim-view of this build (empty when the build has no viewer).
std::string viewer_path();

/// A new empty directory under the system temp dir, named after the running test; removed by the caller or left
/// for inspection on failure.
std::filesystem::path fresh_temp_dir();

/// Writes `text` to `path` (creating parent directories) and returns the path.
std::filesystem::path write_file(const std::filesystem::path& path, const std::string& text);

/// The bytes of `path` (empty when it cannot be read).
std::string read_file(const std::filesystem::path& path);

} // namespace framesim::testing
