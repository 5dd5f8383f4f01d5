#pragma once
/// A residual error indicator of a frame model's state: where the blended stress field is out of equilibrium.
#include <cstdint>
#include <vector>

#include "framesim/simulation/simulation.hpp"

namespace framesim::pipeline {

/// Per voxel of the material grid, the explicit residual estimator of linear finite elements carried to the
/// voxel grid, J:
///   η_v² = h_c² · V · |r_v|² / E_v,   r_v = Div P (finite-volume, faces of the voxel) + ρ_v g,
/// with P the first Piola stress of the sample holding the voxel, evaluated at the sample's centre, V the voxel
/// volume, E_v its Young's modulus and h_c = (volume of the voxel's frame cell)^(1/3) the local frame spacing
/// (cells: the shape functions' Voronoi labels). A face towards another inside voxel carries ½(P_v + P_n)·n, a
/// free-surface face its prescribed traction 0 (so a stress that does not vanish there shows), a face towards an
/// excluded voxel P_v·n (one-sided). Excluded voxels, whose balance involves unknown reactions or applied forces, get
/// 0: voxels of rigid regions (clamps, grips), of boundary-condition and load boxes, and the voxels holding point
/// forces and springs. g is the sum of the gravity loads at the simulation's current time.
/// For the exact solution r = 0 up to the finite-volume truncation O(voxel); for the frame model r collects
/// the spurious stresses of locking and the kinks of the weights, scaled by the local spacing (the error of a
/// cell is its share of Σ η²). Frame models only (InternalError for the FEM); outside voxels get 0.
std::vector<double> residual_indicator(const simulation::Simulation& simulation);

/// The voxels residual_indicator() leaves out (1 = excluded), #voxels; exposed for tests.
std::vector<std::uint8_t> indicator_excluded_voxels(const simulation::Simulation& simulation);

} // namespace framesim::pipeline
