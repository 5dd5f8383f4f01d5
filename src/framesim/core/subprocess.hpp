#pragma once
/// Running another program without a shell: its arguments are passed as they are, so no path or value a user gives
/// is ever parsed as shell syntax (a quote, a semicolon or `$(...)` in a file name stays part of the name).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace framesim::core {

/// The executable `name` would run as: the first PATH entry holding an executable file of that name (or `name`
/// itself when it contains a '/'); nothing when there is none.
[[nodiscard]] std::optional<std::filesystem::path> find_program(const std::string& name);

/// Runs `argv[0]` (looked up as find_program does) with arguments `argv` (argv[0] included), its standard streams
/// those of this process, and waits for it. Returns its exit status, 128 + the signal that ended it, or −1 when
/// it could not be started (not found, not executable).
int run_program(const std::vector<std::string>& argv);

} // namespace framesim::core
