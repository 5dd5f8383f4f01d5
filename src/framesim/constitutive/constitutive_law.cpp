// Run-time dispatch from LawKind to the per-law kernels.
#include "framesim/constitutive/constitutive_law.hpp"

#include "framesim/constitutive/corotational.hpp"
#include "framesim/constitutive/linear_elasticity.hpp"
#include "framesim/constitutive/mooney_rivlin.hpp"
#include "framesim/constitutive/st_venant_kirchhoff.hpp"
#include "framesim/constitutive/stable_neo_hookean.hpp"
#include "framesim/core/error.hpp"

namespace framesim::constitutive {

namespace {

/// Calls `f(Law{})` with the kernel struct of `kind`.
template <typename Function>
decltype(auto) dispatch(LawKind kind, Function&& f) {
  switch (kind) {
  case LawKind::LINEAR:
    return f(LinearElasticity{});
  case LawKind::COROTATIONAL:
    return f(Corotational{});
  case LawKind::ST_VENANT_KIRCHHOFF:
    return f(StVenantKirchhoff{});
  case LawKind::STABLE_NEO_HOOKEAN:
    return f(StableNeoHookean{});
  case LawKind::MOONEY_RIVLIN:
    return f(MooneyRivlin{});
  }
  FRAMESIM_CHECK(false, "unknown LawKind {}", static_cast<int>(kind));
  return f(LinearElasticity{}); // unreachable
}

} // namespace

double energy_density(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame) {
  return dispatch(kind, [&](auto law) { return law.energy_density(F, lame); });
}

Eigen::Matrix3d first_piola(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame) {
  return dispatch(kind, [&](auto law) { return law.first_piola(F, lame); });
}

Matrix9d first_piola_derivative(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  return dispatch(kind, [&](auto law) { return law.first_piola_derivative(F, lame, project_psd); });
}

StressEvaluation energy_and_stress(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame) {
  return dispatch(kind, [&](auto law) -> StressEvaluation {
    if constexpr (requires { law.energy_and_stress(F, lame); })
      return law.energy_and_stress(F, lame);
    else
      return {law.energy_density(F, lame), law.first_piola(F, lame)};
  });
}

LawEvaluation evaluate(LawKind kind, const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  return dispatch(kind, [&](auto law) { return law.evaluate(F, lame, project_psd); });
}

} // namespace framesim::constitutive
