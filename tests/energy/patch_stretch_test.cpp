// The linear patch test of the frame model (a patch test with an exact answer): a block 0.4 × 0.1 × 0.1 m
// (voxel 0.025 m, E = 1e5 Pa, ν = 0, linear law) whose two end voxel layers are REGION user frames (rigid
// bodies), the left one held, the right one moved by +1 cm along x, with 3 or 8 automatic frames, static. The
// exact answer is the uniform stretch between the regions' inner faces: u_x = δ (x − x_0)/(x_1 − x_0), u_y = u_z = 0
// (and u = 0 / δ on the regions). That field is not in the frames' span (measured, see below), so the test also
// runs the true linear patch test: both region frames prescribed with the global affine stretch, whose exact
// answer u = ε (x − x_0) everywhere is in the span. Consistency of the weight derivatives
// (Σ_s V_s ∇w_i(p_s) = ∮ w_i n dA) is what the smoothed gradients (quadrature/smoothed_gradients.hpp) add.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <Eigen/Dense>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/solve/newton.hpp"

namespace framesim {
namespace {

constexpr double H = 0.025;
constexpr int NX = 16, NY = 4, NZ = 4;      // 0.4 × 0.1 × 0.1 m
constexpr double STRETCH = 0.01;            // metres, the right region's motion along x
constexpr double X0 = H, X1 = (NX - 1) * H; // inner faces of the two regions

struct PatchResult {
  double max_error = 0.0;          ///< max over voxel centres of |u − u_exact| / STRETCH
  double max_representation = 0.0; ///< the same for the least-squares best fit of u_exact by the frames
  bool converged = false;
  std::size_t samples = 0;
};

/// @param affine_ends  false: the regions are held / translated rigidly (the stretch between their inner faces);
///                     true: both region frames follow the global affine stretch u = ε (x − X0) e_x (t and A)
PatchResult patch(int automatic_frames, quadrature::SampleMode mode, quadrature::GradientMode gradients,
                  bool affine_ends = false) {
  geometry::VoxelGrid grid;
  grid.dims = {NX, NY, NZ};
  grid.spacing = Eigen::Vector3d::Constant(H);
  material::MaterialImage m = material::MaterialImage::empty(grid);
  for (std::size_t v = 0; v < static_cast<std::size_t>(grid.voxel_count()); ++v) {
    m.inside[v] = 1;
    m.youngs_modulus[v] = 1e5;
    m.poisson_ratio[v] = 0.0;
    m.density[v] = 1000.0;
    m.label[v] = 0;
  }
  std::vector<placement::FrameSource> user(2);
  for (auto& u : user)
    u.kind = placement::FrameSource::Kind::REGION;
  user[0].box = Eigen::AlignedBox3d(Eigen::Vector3d(-1.0, -1.0, -1.0), Eigen::Vector3d(X0, 1.0, 1.0));
  user[1].box = Eigen::AlignedBox3d(Eigen::Vector3d(X1, -1.0, -1.0), Eigen::Vector3d(1.0, 1.0, 1.0));
  placement::PlacementOptions placement;
  placement.count = automatic_frames;
  const placement::FramePlacement frames = placement::place_frames(m, user, placement);
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames.frames, {});
  quadrature::SampleOptions so;
  so.mode = mode;
  so.gradients = gradients;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, so);
  const auto type = kinematics::FrameType::AFFINE;
  energy::ElasticEnergyOptions eo;
  eo.law = constitutive::LawKind::LINEAR;
  auto elastic = std::make_shared<energy::ElasticEnergy>(type, sf.frame_positions, samples.samples, eo);
  energy::TotalEnergy total(elastic->dof_count());
  total.add(elastic);
  Eigen::VectorXd prescribed = kinematics::rest_dofs(type, sf.frame_positions);
  const double strain = STRETCH / (X1 - X0);
  if (affine_ends) {
    for (int r = 0; r < 2; ++r) {
      prescribed[12 * r + 0] += strain * (sf.frame_positions[static_cast<std::size_t>(r)].x() - X0); // t_x
      prescribed[12 * r + 3] += strain;                                                              // A_xx
    }
  } else {
    prescribed[12 * 1 + 0] += STRETCH; // frame 1 (the right region): t_x
  }
  const std::vector<std::int32_t> held = {0, 1};
  const energy::ReducedObjective reduced(total, energy::fixed_frame_mask(type, sf.frame_count(), held), prescribed);
  Eigen::VectorXd q = reduced.to_reduced(prescribed);
  solve::NewtonOptions newton;
  newton.gradient_tolerance = 1e-14;
  PatchResult r;
  r.samples = samples.size();
  r.converged = solve::newton(reduced, q, newton).converged();

  const energy::MassPoints points = energy::mass_points(m, sf);
  const kinematics::LinearMap map(type, sf.frame_positions, points.points, kinematics::MapOrder::POINT);
  const auto exact = [&](const Eigen::Vector3d& p) {
    const double t = affine_ends ? (p.x() - X0) / (X1 - X0) : std::clamp((p.x() - X0) / (X1 - X0), 0.0, 1.0);
    return Eigen::Vector3d(STRETCH * t, 0.0, 0.0);
  };
  const std::vector<Eigen::Vector3d> x = map.points(reduced.to_full(q));
  for (std::size_t p = 0; p < x.size(); ++p) {
    const Eigen::Vector3d& p0 = points.points[p].rest_position;
    r.max_error = std::max(r.max_error, (x[p] - p0 - exact(p0)).norm() / STRETCH);
  }
  // Is u_exact in the frames' span at all? Least squares over the free DOFs, x(q) linear: x = x(q_0) + J dq.
  const Eigen::VectorXd q0 = reduced.to_full(reduced.to_reduced(prescribed));
  const std::vector<Eigen::Vector3d> x0 = map.points(q0);
  const Eigen::Index n_free = q.size();
  Eigen::MatrixXd J(3 * static_cast<Eigen::Index>(x.size()), n_free);
  Eigen::VectorXd b(J.rows());
  for (std::size_t p = 0; p < x.size(); ++p)
    b.segment<3>(3 * static_cast<Eigen::Index>(p)) =
        points.points[p].rest_position + exact(points.points[p].rest_position) - x0[p];
  for (Eigen::Index c = 0; c < n_free; ++c) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n_free);
    e[c] = 1.0;
    const std::vector<Eigen::Vector3d> xc = map.points(reduced.to_full(reduced.to_reduced(prescribed) + e));
    for (std::size_t p = 0; p < x.size(); ++p)
      J.block<3, 1>(3 * static_cast<Eigen::Index>(p), c) = xc[p] - x0[p];
  }
  const Eigen::VectorXd dq = J.completeOrthogonalDecomposition().solve(b);
  const Eigen::VectorXd residual = J * dq - b;
  for (std::size_t p = 0; p < x.size(); ++p)
    r.max_representation =
        std::max(r.max_representation, residual.segment<3>(3 * static_cast<Eigen::Index>(p)).norm() / STRETCH);
  return r;
}

TEST(EnergyPatch, UniformStretchBetweenRigidRegions) {
  // Printed for every configuration; asserted for voxel samples. Measured (max |u − u_exact|/δ over voxel centres,
  // region-transition weights: the end regions reach two voxels into the bar, shape/region_transition.hpp):
  //   rigid ends:  fitted 3.8e-2 (3 frames) / 1.5e-1 (8), smoothed 2.6e-2 / 3.2e-2; the uniform stretch between
  //                rigid regions is NOT in the frames' span (best least-squares fit 1.9e-2 / 2.1e-2, against
  //                3.7e-2 with the plain Voronoi weights: the regions' weights w_r(x) times their rigid motion cannot
  //                be cancelled by the free frames' w_i·affine), so no quadrature can reach 1e-9 here; smoothed
  //                gradients bring the solution to near the best fit.
  //   affine ends: (both region frames follow the global stretch: in the span to 1e-14) fitted 2.7e-2 / 1.4e-1,
  //                smoothed 6.4e-3 / 8.1e-3. Not round-off: SCNI makes the translation modes consistent
  //                (Σ_s V_s ∇̃w_i = ∮ w_i n dA), but the affine modes' derivative w_i I + (p − c_i)∇̃w_iᵀ is not the
  //                cell mean of ∇(w_i (p − c_i)) (that needs a per-influence 3×3 weight matrix in the kinematics).
  //   region samples (one point each, 11 / 50 samples): 0.17–0.32 either way (under-integrated, not asserted).
  for (const int n : {3, 8})
    for (const auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION})
      for (const bool affine : {false, true}) {
        PatchResult r[2];
        for (const auto g : {quadrature::GradientMode::FITTED, quadrature::GradientMode::SMOOTHED}) {
          const PatchResult& p = r[g == quadrature::GradientMode::SMOOTHED] = patch(n, mode, g, affine);
          std::cout << "[patch] " << (affine ? "affine ends, " : "rigid ends, ") << n << " automatic frames, "
                    << to_string(mode) << " samples (" << p.samples << "), " << to_string(g)
                    << " gradients: max |u − u_exact|/δ = " << p.max_error << ", best representable "
                    << p.max_representation << (p.converged ? "" : " NOT CONVERGED") << "\n";
          EXPECT_TRUE(p.converged);
        }
        if (mode != quadrature::SampleMode::VOXEL)
          continue;
        const PatchResult& fitted = r[0];
        const PatchResult& smoothed = r[1];
        if (affine) {
          EXPECT_LT(smoothed.max_representation, 1e-12);
          EXPECT_LT(smoothed.max_error, 1e-2);
          EXPECT_LT(smoothed.max_error, 0.25 * fitted.max_error);
        } else {
          EXPECT_GT(smoothed.max_representation, 0.015); // the rigid-end stretch is not representable
          EXPECT_LT(smoothed.max_error, 1.6 * smoothed.max_representation);
          EXPECT_LE(smoothed.max_error, fitted.max_error);
        }
      }
}

} // namespace
} // namespace framesim
