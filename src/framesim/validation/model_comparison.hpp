#pragma once
/// How far one simulated model (the frames, or a coarser FEM) is from another (the reference FEM) on the same scene.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/simulation/simulation.hpp"

namespace framesim::validation {

/// Displacements u = x − p of every inside voxel centre of a model's material image, in increasing voxel order.
struct VoxelDisplacements {
  std::vector<std::int64_t> voxels; ///< linear voxel indices, increasing
  std::vector<Eigen::Vector3d> u;   ///< metres
  std::vector<double> volumes;      ///< m³ per voxel
};

/// The displacement of `simulation`'s current state at every inside voxel centre.
VoxelDisplacements voxel_displacements(const simulation::Simulation& simulation);

/// Displacement of `simulation`'s current state at the rest point `point` (metres). Throws InputError naming
/// `where` when the point lies outside the object.
Eigen::Vector3d displacement_at(const simulation::Simulation& simulation, const Eigen::Vector3d& point,
                                const std::string& where);

/// One probe's displacement in both models.
struct ProbeComparison {
  std::string name;
  Eigen::Vector3d model = Eigen::Vector3d::Zero();     ///< metres
  Eigen::Vector3d reference = Eigen::Vector3d::Zero(); ///< metres
  /// |u_model − u_ref| / |u_ref| (|u_model − u_ref| when u_ref = 0).
  [[nodiscard]] double relative_error() const {
    const double r = reference.norm();
    return r > 0.0 ? (model - reference).norm() / r : (model - reference).norm();
  }
};

/// Errors of a model against a reference, over all voxel centres (volume-weighted) and at the scene's probes.
struct ModelComparison {
  double l2_error = 0.0;               ///< sqrt(Σ V |u − u_ref|²) / sqrt(Σ V |u_ref|²)
  double max_error = 0.0;              ///< max |u − u_ref| / max |u_ref|
  double max_reference = 0.0;          ///< max |u_ref|, metres
  double energy_model = 0.0;           ///< elastic energy of the model's state, J
  double energy_reference = 0.0;       ///< elastic energy of the reference's state, J
  std::vector<ProbeComparison> probes; ///< the scene's output probes, in order
  std::vector<double> voxel_error;     ///< #voxels of the grid: |u − u_ref| / max |u_ref|, NaN outside
  VoxelDisplacements model;
  VoxelDisplacements reference;
  /// (E − E_ref) / E_ref (0 when both are 0).
  [[nodiscard]] double energy_error() const {
    return energy_reference != 0.0 ? (energy_model - energy_reference) / energy_reference : energy_model;
  }
};

/// Compares the current states of `model` and `reference`, which must simulate the same material image (same grid
/// and inside voxels; checked, InputError otherwise) with the same probes.
ModelComparison compare_models(const simulation::Simulation& model, const simulation::Simulation& reference);

/// Displacement of `simulation`'s current state at each rest point of `points` (metres), #points: x(q) − x(q0)
/// through simulation::Simulation::point_influences, so that a point up to one voxel outside the object gets the
/// displacement of the material it is attached to (a FEM projects it onto the nearest element; x(q0) is that
/// projection) rather than a spurious offset. `where(i)` names point i in the InputError thrown when it lies farther
/// outside.
std::vector<Eigen::Vector3d> displacements_at(const simulation::Simulation& simulation,
                                              std::span<const Eigen::Vector3d> points,
                                              const std::function<std::string(std::size_t)>& where);

/// compare_models for a `model` whose material image has a different grid than `reference`'s (e.g. a coarser FEM
/// of the same physical problem against the fine FEM): the model's displacement is evaluated at the reference's
/// inside voxel centres (displacements_at), and every error is taken over the reference's voxels with its volumes,
/// exactly as compare_models does (`voxel_error` has the reference grid's #voxels; `model.voxels` and
/// `model.volumes` are the reference's). Probes are the reference's, evaluated in both models. Works for any grids,
/// the same one included. Throws InputError naming the voxel (or probe) when a reference voxel centre lies more than
/// one of the model's voxels outside the model's object.
ModelComparison compare_models_across_grids(const simulation::Simulation& model,
                                            const simulation::Simulation& reference);

} // namespace framesim::validation
