#pragma once
/// Memory before large allocations: an estimate is checked against what the machine has (and an optional limit,
/// `framesim --max-memory`) before the material image, the shape functions, the FEM's integration data and a
/// sparse Cholesky factor are allocated, so that a run too large for the machine stops at once with the estimate
/// and what to change, instead of swapping the machine to a halt or being killed.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace framesim {

/// Memory the system can still give without swapping, bytes: /proc/meminfo's MemAvailable, lowered to the cgroup's
/// limit (memory.max − memory.current) where one is set. nullopt when neither can be read.
[[nodiscard]] std::optional<std::size_t> available_memory();

/// This process's resident memory now, bytes (/proc/self/statm); 0 when it cannot be read.
[[nodiscard]] std::size_t resident_memory();

/// The peak resident memory allowed to this process (0: none beyond the machine's); `framesim --max-memory`.
void set_memory_limit(std::size_t bytes);
[[nodiscard]] std::size_t memory_limit();

/// Parses a memory size: a number of bytes with an optional suffix K, M, G or T (powers of 1024; "B", "iB" and
/// lower case accepted), e.g. "8G", "512MiB", "1.5g". Throws InputError naming `where` and the text otherwise.
[[nodiscard]] std::size_t parse_memory_size(std::string_view text, std::string_view where);

/// "1.23 GB" (powers of 1000 for reading; exact bytes are in the logs at debug level).
[[nodiscard]] std::string format_bytes(double bytes);

/// Checks that `bytes` more can be allocated for `what`: throws InputError with the estimate, what is available
/// or allowed, and `advice` (what to change) when the estimate exceeds the available memory, or when the resident
/// memory plus the estimate exceeds memory_limit(). Logs the estimate at debug level either way.
void require_memory(std::string_view what, double bytes, std::string_view advice);

} // namespace framesim
