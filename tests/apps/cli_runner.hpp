#pragma once
// Running the framesim command-line tool from tests.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>

#include <nlohmann/json.hpp>

#include "support/paths.hpp"

namespace framesim::testing {

struct CliRun {
  int exit_code = -1;
  std::string output; // stdout and stderr
};

/// Runs the shell command `command` (stderr joined to stdout) and returns its exit status and output.
inline CliRun run_command(const std::string& command) {
  CliRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe)
    return r;
  std::array<char, 4096> buffer{};
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe))
    r.output += buffer.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// Runs `framesim <arguments>` (this build's tool, cli_path()) and returns its exit status and output.
inline CliRun run_cli(const std::string& arguments) {
  return run_command(cli_path() + " " + arguments + " 2>&1");
}

inline nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

} // namespace framesim::testing
