#pragma once
/// `framesim run world.json`: the bodies of a world file stepped together (scene/world.hpp).
#include <filesystem>

#include "run_command.hpp"

namespace framesim::cli {

/// Whether the JSON file at `path` is a world file (it has "bodies"). Throws InputError when unreadable.
bool is_world_file(const std::filesystem::path& path);

/// Precomputes every body, steps the world and writes each body's series into `arguments.output`/<body name>/ and
/// one stats.json (per step: the joint solve, energies, the smallest body–body and obstacle distances, the contact
/// forces on each body). Returns 0 or EXIT_SOLVER_FAILED; throws InputError on bad input.
int run_world(const RunArguments& arguments);

} // namespace framesim::cli
