/// Micro-benchmarks of the constitutive stage: ψ, P, ∂P/∂F (exact and PSD-projected) and the combined evaluation
/// per sample for every law, at a fixed generic deformation gradient (ns per evaluation).
#include <benchmark/benchmark.h>

#include "framesim/constitutive/constitutive_law.hpp"

namespace {

using namespace framesim;
using namespace framesim::constitutive;

/// A generic F (det ≈ 0.98, no symmetry) so no kernel takes a shortcut.
Eigen::Matrix3d generic_deformation() {
  Eigen::Matrix3d F;
  F << 1.10, 0.20, -0.05, -0.10, 0.95, 0.15, 0.07, -0.12, 1.02;
  return F;
}

enum class Quantity { ENERGY, STRESS, TANGENT, PROJECTED_TANGENT, ALL };

void law_kernel(benchmark::State& state, LawKind kind, Quantity quantity) {
  const LameParameters lame = lame_parameters(1e5, 0.3);
  Eigen::Matrix3d F = generic_deformation();
  for (auto _ : state) {
    benchmark::DoNotOptimize(F.data());
    switch (quantity) {
    case Quantity::ENERGY:
      benchmark::DoNotOptimize(energy_density(kind, F, lame));
      break;
    case Quantity::STRESS:
      benchmark::DoNotOptimize(first_piola(kind, F, lame));
      break;
    case Quantity::TANGENT:
      benchmark::DoNotOptimize(first_piola_derivative(kind, F, lame));
      break;
    case Quantity::PROJECTED_TANGENT:
      benchmark::DoNotOptimize(first_piola_derivative(kind, F, lame, true));
      break;
    case Quantity::ALL:
      benchmark::DoNotOptimize(evaluate(kind, F, lame));
      break;
    }
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::string(to_string(kind)));
}

void register_all() {
  constexpr std::pair<Quantity, const char*> QUANTITIES[] = {{Quantity::ENERGY, "psi"},
                                                             {Quantity::STRESS, "P"},
                                                             {Quantity::TANGENT, "dPdF"},
                                                             {Quantity::PROJECTED_TANGENT, "dPdF_psd"},
                                                             {Quantity::ALL, "evaluate"}};
  for (const LawKind kind : all_law_kinds())
    for (const auto& [quantity, name] : QUANTITIES)
      benchmark::RegisterBenchmark(("BM_" + std::string(to_string(kind)) + "/" + name).c_str(), law_kernel, kind,
                                   quantity);
}

} // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
    return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
