// Once warm, an implicit Euler step (Newton, Hessian assembly into the fixed pattern, factorisation, solve, line
// search) calls malloc not once in framesim's own code. The test binary counts malloc/calloc/realloc by interposing
// them on glibc (not under sanitizers, which own malloc). CHOLMOD allocates its work arrays in every factorisation
// and solve (the permuted transpose, the supernodal update matrix, the solution); those calls, made from
// SuiteSparse's shared libraries, are counted apart and reported: once warm, glibc serves them from pages the
// process already has (bench/step_targets_bench counts page_faults per step: 0 on its 10- and 100-frame scenes).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Core>

#include <nlohmann/json.hpp>

#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/solve/blas_threads.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define FRAMESIM_COUNTS_ALLOCATIONS 1
#include <dlfcn.h>
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0}; ///< calls from anywhere but SuiteSparse
std::atomic<long> g_suitesparse{0}; ///< calls from SuiteSparse's libraries (CHOLMOD, its AMD/COLAMD, its config)
/// Whether the caller's code lies in one of SuiteSparse's shared libraries (dladdr does not allocate).
bool from_suitesparse(void* caller) {
  Dl_info info{};
  if (dladdr(caller, &info) == 0 || info.dli_fname == nullptr)
    return false;
  for (const char* name : {"libcholmod", "libsuitesparseconfig", "libamd", "libcamd", "libcolamd", "libccolamd"})
    if (std::strstr(info.dli_fname, name) != nullptr)
      return true;
  return false;
}
void count(void* caller) {
  if (!g_counting.load(std::memory_order_relaxed))
    return;
  if (from_suitesparse(caller))
    g_suitesparse.fetch_add(1, std::memory_order_relaxed);
  else
    g_allocations.fetch_add(1, std::memory_order_relaxed);
}
} // namespace
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);
void* malloc(std::size_t size) {
  count(__builtin_return_address(0));
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count(__builtin_return_address(0));
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count(__builtin_return_address(0));
  return __libc_realloc(p, size);
}
void free(void* p) {
  __libc_free(p);
}
}
#endif

namespace framesim::simulation {
namespace {

/// A clamped beam under gravity (the shape of bench/step_targets_bench.cpp, smaller), dynamic, `frames` affine
/// frames, elastons with the moment cubature; `elasticity` adds keys to /elasticity (JSON object text).
[[maybe_unused]] nlohmann::json beam(int frames, const std::string& law,
                                     const std::string& elasticity) { // unused where malloc is not counted
  nlohmann::json doc = nlohmann::json::parse(R"({
    "grid": {"voxel_size": 0.02, "bounds": {"min": [0, 0, 0], "max": [0.6, 0.12, 0.12]}},
    "materials": [{"name": "gel", "E": 1e5, "nu": 0.3, "rho": 1000}],
    "shapes": [{"type": "box", "min": [0, 0, 0], "max": [0.6, 0.12, 0.12], "material": "gel"}],
    "loads": [{"type": "gravity", "acceleration": [0, 0, -9.81]}],
    "boundary_conditions": [{"type": "clamp", "region": {"min": [0, 0, 0], "max": [0.02, 0.12, 0.12]}}],
    "analysis": {"type": "dynamic", "steps": 1, "time_step": 0.01},
    "samples": {"mode": "elaston"}
  })");
  doc["frames"] = {{"count", frames}};
  doc["elasticity"] = nlohmann::json::parse(elasticity);
  doc["elasticity"]["law"] = law;
  return doc;
}

TEST(StepAllocationCounter, SeesAVectorAndAnEigenVector) {
#ifndef FRAMESIM_COUNTS_ALLOCATIONS
  GTEST_SKIP() << "malloc is not counted in this build (sanitizers own it)";
#else
  g_allocations = 0;
  g_counting = true;
  std::vector<double> v(100, 1.0);
  Eigen::VectorXd w = Eigen::VectorXd::Constant(100, 2.0);
  g_counting = false;
  EXPECT_EQ(v.size() + static_cast<std::size_t>(w.size()), 200u);
  EXPECT_EQ(g_allocations.load(), 2);
#endif
}

class StepAllocations : public ::testing::TestWithParam<std::tuple<int, std::string, std::string>> {};

TEST_P(StepAllocations, NoneOnceWarm) {
#ifndef FRAMESIM_COUNTS_ALLOCATIONS
  GTEST_SKIP() << "malloc is not counted in this build (sanitizers own it)";
#else
  const auto& [frames, law, elasticity] = GetParam();
  const scenefile::Scene scene =
      scenefile::parse_scene(beam(frames, law, elasticity).dump(), "step_allocation_test.json");
  const model::Precomputation pre = pipeline::precompute(scene);
  Simulation sim(scene, pre);
  for (int s = 0; s < 3; ++s) // warm: workspaces sized, patterns bound, symbolic factorisation done
    ASSERT_TRUE(sim.step().ok());
  // OpenBLAS's threaded dpotrf/dsyrk (under CHOLMOD) allocate job arrays in every call; single-threaded they do
  // not. framesim's own code allocates nothing either way.
  const int blas = solve::blas_threads();
  solve::set_blas_threads(1);
  (void)sim.step(); // one warm step at this BLAS thread count
  g_allocations = 0;
  g_suitesparse = 0;
  g_counting = true;
  int iterations = 0;
  bool ok = true;
  for (int s = 0; s < 3; ++s) {
    const StepReport report = sim.step();
    ok = ok && report.ok();
    iterations += report.solve.iterations;
  }
  g_counting = false;
  if (blas > 0)
    solve::set_blas_threads(blas);
  ASSERT_TRUE(ok);
  EXPECT_GE(iterations, 3);
  EXPECT_EQ(g_allocations.load(), 0) << "mallocs in 3 steps (" << iterations << " Newton iterations) of "
                                     << sim.free_dof_count() << " DOFs";
  std::printf("%d frames: %ld allocations by SuiteSparse in 3 steps (%d Newton iterations)\n", frames,
              g_suitesparse.load(), iterations);
#endif
}

// frames.count 4 (the dense LDLT), 10 and 40 (CHOLMOD); two laws; the corotational law as the relaxed stiffness by
// parts (its default here), at every cubature point and with one rotation per sample. The counts report the free
// DOFs on failure.
INSTANTIATE_TEST_SUITE_P(
    Beams, StepAllocations,
    ::testing::Values(std::make_tuple(4, std::string("corotational"), std::string("{}")),
                      std::make_tuple(10, std::string("corotational"), std::string("{}")),
                      std::make_tuple(10, std::string("corotational"), std::string(R"({"relaxation": false})")),
                      std::make_tuple(10, std::string("corotational"),
                                      std::string(R"({"relaxation": false, "rotation": "sample"})")),
                      std::make_tuple(40, std::string("stable_neo_hookean"), std::string("{}"))));

} // namespace
} // namespace framesim::simulation
