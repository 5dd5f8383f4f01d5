// A structured mutation fuzzer over every example scene: JSON-aware mutations (a value replaced by 0, −1, ±1e308, a
// huge count, a string, null, true, an empty array or object; a key deleted; an array element duplicated or
// dropped; the text cut short) with a fixed seed and a time budget per example, each run in process through
// parse_scene, the precomputation, the simulation's construction and one step. Pass: every input either runs or
// stops with an InputError (a located message); an InternalError, any other exception, a crash or a sanitizer
// report fails. Inputs that once failed are replayed by InputsThatOnceFailedGiveALocatedError.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "support/paths.hpp"

namespace framesim {
namespace {

using nlohmann::json;

/// Seconds of mutations per example (the first mutations always run, whatever their cost).
constexpr double BUDGET_SECONDS = 6.0;
constexpr int MIN_MUTATIONS = 4;
constexpr std::uint64_t SEED = 20261225;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Every JSON pointer in `doc` (the root excluded).
void collect_pointers(const json& doc, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  if (doc.is_object()) {
    for (const auto& [key, value] : doc.items()) {
      out.push_back(at / key);
      collect_pointers(value, at / key, out);
    }
  } else if (doc.is_array()) {
    for (std::size_t i = 0; i < doc.size(); ++i) {
      out.push_back(at / i);
      collect_pointers(doc[i], at / i, out);
    }
  }
}

/// The outcome of one input: empty when it ran or gave an InputError, else what went wrong.
std::string run_input(const std::string& text, const std::filesystem::path& file) {
  try {
    const scenefile::Scene scene = scenefile::parse_scene(text, file);
    if (scene.simulation.analysis.steps < 0)
      return {};
    const model::Precomputation pre = pipeline::precompute(scene);
    simulation::Simulation sim(scene, pre);
    (void)sim.step();
    return {};
  } catch (const InputError&) {
    return {};
  } catch (const InternalError& e) {
    return std::string("internal error: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("exception: ") + e.what();
  }
}

/// One mutation of `doc` (or of its text), described in `what`.
std::string mutate(const json& doc, std::mt19937_64& rng, std::string& what) {
  std::vector<json::json_pointer> pointers;
  collect_pointers(doc, json::json_pointer(), pointers);
  std::uniform_int_distribution<std::size_t> pick(0, pointers.size() - 1);
  std::uniform_int_distribution<int> kind(0, 13);
  const int k = kind(rng);
  const std::string text = doc.dump(2);
  if (k == 13) { // the file cut short
    std::uniform_int_distribution<std::size_t> cut(0, text.size() - 1);
    const std::size_t n = cut(rng);
    what = "cut at byte " + std::to_string(n);
    return text.substr(0, n);
  }
  json mutated = doc;
  const json::json_pointer& at = pointers[pick(rng)];
  const std::vector<json> values = {0,   -1,     1e308,      -1e308,        2147483647,    1e-300,
                                    "x", json(), json(true), json::array(), json::object()};
  if (k < static_cast<int>(values.size())) {
    mutated[at] = values[static_cast<std::size_t>(k)];
    what = at.to_string() + " = " + values[static_cast<std::size_t>(k)].dump();
  } else if (k == 11) { // a key or an element deleted
    const json::json_pointer parent = at.parent_pointer();
    json& container = mutated[parent];
    if (container.is_object())
      container.erase(at.back());
    else
      container.erase(static_cast<std::size_t>(std::stoul(at.back())));
    what = "deleted " + at.to_string();
  } else { // an element duplicated (or a value wrapped in an array)
    const json::json_pointer parent = at.parent_pointer();
    json& container = mutated[parent];
    if (container.is_array()) {
      container.push_back(container[static_cast<std::size_t>(std::stoul(at.back()))]);
      what = "duplicated " + at.to_string();
    } else {
      mutated[at] = json::array({mutated[at]});
      what = "wrapped " + at.to_string();
    }
  }
  return mutated.dump(2);
}

/// Inputs the fuzzer once found failing (an internal error), replayed every run: each now gives an InputError.
TEST(SceneFuzz, InputsThatOnceFailedGiveALocatedError) {
  struct Case {
    const char* example;
    const char* pointer;
    json value;
  };
  const std::vector<Case> cases = {
      {"layered_bar.json", "/materials/0/E", 1e308},                        // overflowed the relaxed stiffness
      {"twist_dqs.json", "/boundary_conditions/1/rotation/angle", 1e308},   // a non-finite rotation
      {"twist_dqs.json", "/boundary_conditions/1/rotation/angle", -1e308}}; // the same
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << c.example << ", " << c.pointer << " = " << c.value.dump());
    const std::filesystem::path file = testing::source_dir() / "examples" / c.example;
    json doc = json::parse(read_text(file));
    doc[json::json_pointer(c.pointer)] = c.value;
    EXPECT_EQ(run_input(doc.dump(), file), "");
    EXPECT_THROW((void)scenefile::parse_scene(doc.dump(), file), InputError);
  }
}

TEST(SceneFuzz, MutatedExamplesRunOrGiveALocatedError) {
  const std::filesystem::path examples = testing::source_dir() / "examples";
  std::vector<std::filesystem::path> scenes;
  for (const auto& entry : std::filesystem::directory_iterator(examples))
    if (entry.path().extension() == ".json")
      scenes.push_back(entry.path());
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 10u);
  // Thousands of runs: only errors are logged (restored at the end).
  const spdlog::level::level_enum level = logger().level();
  logger().set_level(spdlog::level::err);
  int total = 0;
  int failures = 0;
  for (std::size_t e = 0; e < scenes.size(); ++e) {
    const json doc = json::parse(read_text(scenes[e]));
    if (doc.contains("bodies"))
      continue; // world files: scenefile::load_world, fuzzed through their bodies' scenes
    std::mt19937_64 rng(SEED + e);
    const auto start = std::chrono::steady_clock::now();
    int count = 0;
    while (count < MIN_MUTATIONS ||
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < BUDGET_SECONDS) {
      std::string what;
      const std::string text = mutate(doc, rng, what);
      const std::string problem = run_input(text, scenes[e]);
      ++count;
      if (!problem.empty()) {
        ++failures;
        ADD_FAILURE() << scenes[e].filename().string() << ", " << what << ": " << problem;
      }
    }
    total += count;
    RecordProperty(scenes[e].stem().string(), count);
  }
  logger().set_level(level);
  RecordProperty("inputs", total);
  RecordProperty("failures", failures);
  EXPECT_GT(total, 100);
}

} // namespace
} // namespace framesim
