// libFuzzer entry point of the obj reader harness (fuzz/harnesses.hpp).
#include <cstddef>
#include <cstdint>

#include "harnesses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return framesim::fuzz::run_or_abort(&framesim::fuzz::obj, data, size);
}
