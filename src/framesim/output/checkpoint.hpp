#pragma once
/// Checkpoints of `framesim run`: what a killed or interrupted run needs to be continued bit-identically
/// (`framesim run --resume DIR`).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/output/result_writer.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::output {

/// One checkpoint: the run state at a step and the run's counters up to it (the series writes up to it are the
/// rows of probes.csv, ResultWriter::written_up_to). At the step of a checkpoint the run calls
/// Simulation::reset_solver_state(), so the steps after it depend on this state only, and a Simulation restored from it
/// computes them exactly as the run did.
struct Checkpoint {
  std::filesystem::path scene;        ///< the scene file the run read
  std::vector<std::string> overrides; ///< the --set overrides, without the step count
  std::uint64_t scene_hash = 0;       ///< scene_fingerprint() of the scene's text and the overrides
  int steps = 0;                      ///< the run's step count
  int every = 0;                      ///< checkpoints every this many steps
  simulation::Simulation::RunState state;
  nlohmann::json stats; ///< stats.json as far as this step (counters; the step reports are in steps.jsonl)
};

/// `DIR/checkpoint.bin`: the file a run directory keeps its last checkpoint in.
[[nodiscard]] std::filesystem::path checkpoint_path(const std::filesystem::path& directory);

/// A 64-bit FNV-1a hash of the scene file's bytes and the overrides, to tell whether a resumed run reads the
/// same scene. Throws InputError naming the file when it cannot be read.
[[nodiscard]] std::uint64_t scene_fingerprint(const std::filesystem::path& scene,
                                              const std::vector<std::string>& overrides);

/// Writes the checkpoint atomically (io::AtomicFile): a kill at any point leaves the previous checkpoint or this
/// one. The binary layout (native byte order: a checkpoint resumes on the machine kind that wrote it) is a magic
/// line, the metadata as JSON, the state vectors as raw doubles, and a trailing FNV-1a checksum of all before it.
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);

/// Reads a checkpoint; throws InputError naming the file when it is missing, truncated, corrupt (checksum) or of
/// another format version.
[[nodiscard]] Checkpoint read_checkpoint(const std::filesystem::path& file);

} // namespace framesim::output
