#pragma once
/// The bodies of the reader fuzzers: one function per reader that feeds one input to it and checks the outcome.
///
/// Shared by the libFuzzer entry points (fuzz/*_fuzzer.cpp, built with clang and -fsanitize=fuzzer) and by the
/// regression replay of the GoogleTest suite (tests/fuzz/fuzz_regressions_test.cpp), which runs the same bodies
/// over every file of fuzz/corpus/<target>/ and fuzz/regressions/<target>/.
///
/// The contract every reader must keep: an input either reads, giving a result that satisfies the reader's
/// postconditions (finite geometry, as many values as voxels, indices in range), or is rejected with
/// framesim::InputError whose message names the file. Anything else (InternalError, another exception, a message
/// without the file) is a finding; a crash, a hang or a sanitizer report is one too.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace framesim::fuzz {

/// A reader broke the contract above without crashing: it accepted a result that violates its postconditions,
/// or rejected the input with an InputError that does not name the file.
class ContractViolation : public std::logic_error {
public:
  using std::logic_error::logic_error;
};

/// What one input gave.
struct Outcome {
  bool accepted = false; ///< the reader returned a result
  std::string message;   ///< the InputError's message when it was rejected
};

/// One harness: the input's bytes in, the outcome out; throws ContractViolation, or lets the reader's own
/// non-InputError exceptions through, on a finding.
using Harness = Outcome (*)(std::span<const std::uint8_t> bytes);

/// scenefile::parse_scene on the bytes as scene JSON (parsing and validation only; nothing is built).
Outcome json_scene(std::span<const std::uint8_t> bytes);
/// io::read_scalar_nrrd on the bytes as a .nrrd file.
Outcome nrrd(std::span<const std::uint8_t> bytes);
/// io::read_metaimage on the bytes as a single-file .mha image.
Outcome metaimage(std::span<const std::uint8_t> bytes);
/// io::read_mesh on the bytes as a .obj, .stl or .ply file.
Outcome obj(std::span<const std::uint8_t> bytes);
Outcome stl(std::span<const std::uint8_t> bytes);
Outcome ply(std::span<const std::uint8_t> bytes);

/// A harness by its target name ("json_scene", "nrrd", "metaimage", "obj", "stl", "ply"); nullptr if unknown.
Harness harness(std::string_view target);

/// The libFuzzer body: runs `run` on the input and returns 0, or prints the finding and calls std::abort() so
/// that libFuzzer records the input (an exception escaping LLVMFuzzerTestOneInput would be reported less clearly).
int run_or_abort(Harness run, const std::uint8_t* data, std::size_t size);

/// The file a harness writes its input to (one per process and extension, under the system temp directory;
/// removed at exit). Exposed for tests.
std::filesystem::path input_file(std::string_view extension);

} // namespace framesim::fuzz
