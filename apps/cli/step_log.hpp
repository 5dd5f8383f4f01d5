#pragma once
/// `DIR/steps.jsonl`: the per-step reports of `framesim run`, one JSON line per step, written as the run goes, so
/// a killed run keeps them and a resumed run continues them.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "framesim/io/output_stream.hpp"

namespace framesim::cli {

class StepLog {
public:
  /// Starts `file` empty.
  explicit StepLog(std::filesystem::path file);
  /// Continues `file`: keeps its lines of steps 1 … `last_step` (those must all be there, in order), drops the
  /// rest, and returns the kept reports as an array in `kept`. Throws InputError naming the file otherwise.
  StepLog(std::filesystem::path file, int last_step, nlohmann::json& kept);

  /// Appends one step's report as one line (a single write, flushed: a kill never leaves half a line).
  void append(const nlohmann::json& step);

private:
  void open_for_append();
  std::filesystem::path m_file;
  io::OutputStream m_out;
};

} // namespace framesim::cli
