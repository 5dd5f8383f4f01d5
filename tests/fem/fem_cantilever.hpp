#pragma once
// The homogeneous cantilever of the FEM verification tests, solved by the reference FEM through a scene.
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::testing {

inline constexpr double CANTILEVER_LENGTH = 2.0; ///< free length behind the clamped layer, m
inline constexpr double CANTILEVER_SIDE = 0.4;   ///< square section side, m
inline constexpr double CANTILEVER_E = 1e6;      ///< Pa
inline constexpr double CANTILEVER_LOAD = 1.0;   ///< end shear, N (−z)

/// Timoshenko tip deflection of the cantilever, m: bending P L³ / (3 E I) plus shear P L / (κ G A).
inline double timoshenko_tip_deflection(double nu) {
  const double L = CANTILEVER_LENGTH, a = CANTILEVER_SIDE, E = CANTILEVER_E, P = CANTILEVER_LOAD;
  const double I = a * a * a * a / 12.0, A = a * a, G = E / (2.0 * (1.0 + nu));
  const double kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  return P * L * L * L / (3.0 * E * I) + P * L / (kappa * G * A);
}

/// The scene: beam [−h, L] × [0, a]², the layer x < 0 clamped (held rigidly), a uniform traction on the x = L face
/// summing to P along −z, linear law, probe "tip" at the end face's centre.
inline nlohmann::json cantilever_scene(double voxel, double nu) {
  const double L = CANTILEVER_LENGTH, a = CANTILEVER_SIDE;
  nlohmann::json doc;
  doc["grid"] = {{"voxel_size", voxel}, {"bounds", {{"min", {-voxel, 0.0, 0.0}}, {"max", {L, a, a}}}}};
  doc["materials"] = {{{"name", "m"}, {"E", CANTILEVER_E}, {"nu", nu}, {"rho", 1000.0}}};
  doc["shapes"] = {{{"type", "box"}, {"min", {-voxel, 0.0, 0.0}}, {"max", {L, a, a}}, {"material", "m"}}};
  doc["frames"] = {{"count", 2}};
  doc["elasticity"] = {{"law", "linear"}};
  doc["boundary_conditions"] = {
      {{"type", "clamp"}, {"name", "root"}, {"region", {{"min", {-voxel, 0.0, 0.0}}, {"max", {0.0, a, a}}}}}};
  doc["loads"] = {{{"type", "traction"},
                   {"region", {{"min", {L, 0.0, 0.0}}, {"max", {L, a, a}}}},
                   {"face", "+x"},
                   {"traction", {0.0, 0.0, -CANTILEVER_LOAD / (a * a)}}}};
  doc["output"] = {{"probes", {{{"name", "tip"}, {"point", {L, a / 2, a / 2}}}}}};
  return doc;
}

struct CantileverResult {
  double tip_deflection = 0.0; ///< −u_z at the end face's centre, m
  double timoshenko = 0.0;     ///< timoshenko_tip_deflection(ν), m
  long dofs = 0;
  bool converged = false;
};

/// Solves cantilever_scene(voxel, ν) with the FEM, each voxel split `subdivision`³, `gauss` points per axis.
inline CantileverResult solve_fem_cantilever(double voxel, int subdivision, double nu, int gauss = 3) {
  nlohmann::json doc = cantilever_scene(voxel, nu);
  doc["model"] = {{"kind", "fem"}, {"subdivision", subdivision}, {"gauss_points", gauss}};
  const scenefile::Scene scene = scenefile::parse_scene(doc.dump(), "fem_cantilever.json");
  const model::Precomputation pre = pipeline::precompute(scene, /*frames=*/false);
  simulation::Simulation sim(scene, pre);
  const simulation::StepReport report = sim.step();
  CantileverResult r;
  r.converged = report.ok();
  r.dofs = static_cast<long>(sim.dof_count());
  const kinematics::PointInfluences tip =
      sim.model().point_influences(Eigen::Vector3d(CANTILEVER_LENGTH, CANTILEVER_SIDE / 2, CANTILEVER_SIDE / 2), "tip");
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (const shape_functions::Influence& i : tip.influences)
    x += i.weight * sim.q().segment<3>(3 * static_cast<Eigen::Index>(i.frame));
  r.tip_deflection = -(x - tip.rest_position).z();
  r.timoshenko = timoshenko_tip_deflection(nu);
  return r;
}

} // namespace framesim::testing
