#pragma once
// Running `framesim` as a child process that a test can signal: spawn, wait, and watch its output folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "support/paths.hpp"

extern char** environ;

namespace framesim::testing {

/// Starts this build's `framesim` with `arguments` (no shell), in the background.
inline pid_t spawn_cli(std::vector<std::string> arguments) {
  const std::string cli = cli_path();
  arguments.insert(arguments.begin(), cli);
  std::vector<char*> argv;
  for (std::string& a : arguments)
    argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, cli.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

/// The exit status, or 128 + the signal that killed it.
inline int wait_status(pid_t pid) {
  int status = 0;
  EXPECT_EQ(waitpid(pid, &status, 0), pid);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The data rows of probes.csv (0 while it does not exist).
inline int probe_rows(const std::filesystem::path& out) {
  std::ifstream in(out / "probes.csv");
  int lines = 0;
  for (std::string line; std::getline(in, line);)
    ++lines;
  return std::max(lines - 1, 0);
}

/// Waits until the run has written `rows` probe rows (at most 60 s).
inline void wait_for_rows(const std::filesystem::path& out, int rows) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (probe_rows(out) < rows && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_GE(probe_rows(out), rows) << "the run did not get going";
}

} // namespace framesim::testing
