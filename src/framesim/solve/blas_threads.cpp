#include "framesim/solve/blas_threads.hpp"

#include <dlfcn.h>

namespace framesim::solve {

bool set_blas_threads(int threads) {
  using Setter = void (*)(int);
  // A function pointer from dlsym: the POSIX way to find an optional symbol.
  auto* set = reinterpret_cast<Setter>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set == nullptr || threads < 1)
    return false;
  set(threads);
  return true;
}

int blas_threads() {
  using Getter = int (*)();
  auto* get = reinterpret_cast<Getter>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  return get == nullptr ? 0 : get();
}

} // namespace framesim::solve
