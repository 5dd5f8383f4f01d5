#pragma once
/// A block cache for CHOLMOD's allocations, so that a numeric factorisation in the Newton loop reuses the memory of
/// the last one instead of mapping fresh pages (docs/performance.md: page faults in cholmod_transpose_sym took a
/// quarter of the 100-frame step).
#include <cstddef>

namespace framesim::solve {

/// Installs, once per process (thread-safe; LinearSolver does it before its first use of CHOLMOD), allocation
/// functions for SuiteSparse that round each request up to a power of two (at least 64 bytes) and keep freed
/// blocks in one intrusive list per size (up to 1 GiB in all), so that once warm a factorisation and a solve of
/// the same pattern call malloc no more. Must run before CHOLMOD allocates anything (blocks it does not know are
/// passed to free()).
void install_cholmod_block_cache();

struct CholmodMemoryStats {
  std::size_t cached_bytes = 0; ///< bytes held in free blocks now
  std::size_t reused = 0;       ///< allocations served from the cache
  std::size_t fresh = 0;        ///< allocations that went to malloc
};
/// Counters of the cache (all zero before install_cholmod_block_cache()).
CholmodMemoryStats cholmod_memory_stats();

} // namespace framesim::solve
