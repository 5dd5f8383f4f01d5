// Why by hand: SuiteSparse lets a program replace its malloc/calloc/realloc/free (SuiteSparse_config), but ships no
// caching allocator, and glibc returns the freed top of the heap to the system (M_TRIM_THRESHOLD), so every
// factorisation of a large Hessian faulted its work arrays in again. A size-keyed free list is all that is needed.
#include "framesim/solve/cholmod_memory.hpp"

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>

#include <SuiteSparse_config.h>

namespace framesim::solve {
namespace {

constexpr int CLASSES = 48;  ///< size classes 2^k bytes, k < CLASSES
constexpr int MIN_CLASS = 6; ///< 64 bytes
constexpr std::size_t MAX_CACHED_TOTAL = std::size_t{1} << 30;
constexpr std::uint64_t MAGIC = 0x6672616d6573696dULL; ///< "framesim": marks blocks of this allocator

/// What precedes every block handed out: its size class, the marker, and (while free) the next free block of its
/// class. 32 bytes keep malloc's 16-byte alignment.
struct alignas(16) Header {
  std::size_t size_class;
  std::uint64_t magic;
  Header* next;
  std::size_t unused;
};

struct Cache {
  std::mutex mutex;
  std::array<Header*, CLASSES> free_lists{}; ///< intrusive: no allocation to keep a block
  CholmodMemoryStats stats;
};

Cache& cache() {
  static Cache* instance = new Cache(); // never destroyed: CHOLMOD may free blocks during static destruction
  return *instance;
}

/// The smallest class 2^k >= size.
int class_of(std::size_t size) {
  int k = MIN_CLASS;
  while (k < CLASSES - 1 && (std::size_t{1} << k) < size)
    ++k;
  return k;
}

Header* header_of(void* p) {
  return static_cast<Header*>(p) - 1;
}

void* cached_malloc(std::size_t size) {
  const int k = class_of(size == 0 ? 1 : size);
  if ((std::size_t{1} << k) < size)
    return nullptr; // beyond the largest class
  Cache& c = cache();
  {
    const std::lock_guard lock(c.mutex);
    if (Header* h = c.free_lists[static_cast<std::size_t>(k)]) {
      c.free_lists[static_cast<std::size_t>(k)] = h->next;
      c.stats.cached_bytes -= std::size_t{1} << k;
      ++c.stats.reused;
      return h + 1;
    }
    ++c.stats.fresh;
  }
  auto* h = static_cast<Header*>(std::malloc(sizeof(Header) + (std::size_t{1} << k)));
  if (h == nullptr)
    return nullptr;
  h->size_class = static_cast<std::size_t>(k);
  h->magic = MAGIC;
  h->next = nullptr;
  return h + 1;
}

void cached_free(void* p) {
  if (p == nullptr)
    return;
  Header* h = header_of(p);
  if (h->magic != MAGIC) { // not ours (cannot happen once installed first); hand it back untouched
    std::free(p);
    return;
  }
  const std::size_t bytes = std::size_t{1} << h->size_class;
  Cache& c = cache();
  {
    const std::lock_guard lock(c.mutex);
    if (c.stats.cached_bytes + bytes <= MAX_CACHED_TOTAL) {
      c.stats.cached_bytes += bytes;
      h->next = c.free_lists[h->size_class];
      c.free_lists[h->size_class] = h;
      return;
    }
  }
  h->magic = 0;
  std::free(h);
}

void* cached_calloc(std::size_t count, std::size_t size) {
  if (size != 0 && count > SIZE_MAX / size)
    return nullptr;
  void* p = cached_malloc(count * size);
  if (p != nullptr)
    std::memset(p, 0, count * size);
  return p;
}

void* cached_realloc(void* p, std::size_t size) {
  if (p == nullptr)
    return cached_malloc(size);
  Header* h = header_of(p);
  if (h->magic != MAGIC)
    return std::realloc(p, size);
  const std::size_t capacity = std::size_t{1} << h->size_class;
  if (size <= capacity)
    return p;
  void* q = cached_malloc(size);
  if (q == nullptr)
    return nullptr; // realloc semantics: p stays valid
  std::memcpy(q, p, capacity);
  cached_free(p);
  return q;
}

} // namespace

void install_cholmod_block_cache() {
  static std::once_flag once;
  std::call_once(once, [] {
    (void)cache();
    SuiteSparse_config.malloc_func = cached_malloc;
    SuiteSparse_config.calloc_func = cached_calloc;
    SuiteSparse_config.realloc_func = cached_realloc;
    SuiteSparse_config.free_func = cached_free;
  });
}

CholmodMemoryStats cholmod_memory_stats() {
  Cache& c = cache();
  const std::lock_guard lock(c.mutex);
  return c.stats;
}

} // namespace framesim::solve
