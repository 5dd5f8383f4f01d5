// The frames' stiffness of the least-energy fine field with the frames' field as its L2 projection.
#include "framesim/energy/relaxed_stiffness.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <fmt/format.h>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/energy/relaxed_field_data.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/solve/blas_threads.hpp"

namespace framesim::energy {
namespace {

/// Right-hand sides per block of the fine solves (bounds the dense workspace to 3N · this doubles).
constexpr Eigen::Index SOLVE_BLOCK = 64;

constexpr std::string_view RELAXED_ADVICE =
    "use a larger /grid/voxel_size, /elasticity/fine_element \"hex8\" (about a quarter of the fine DOFs) or "
    "/elasticity/relaxation false, or raise --max-memory";
/// Eigenvalues of the frames' Gram matrix Φᵀ D Φ below this fraction of the largest are directions of a frame basis
/// dependent at the voxel resolution (round-off of S would dominate their constraints below about 1e-8).
constexpr double DEPENDENT_TOLERANCE = 1e-7;

/// Whether points fix a rigid body: at least three that do not lie on one line.
bool anchors_rigid_motion(const std::vector<Eigen::Vector3d>& points, double h) {
  if (points.size() < 3)
    return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points)
    mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points)
    covariance += (p - mean) * (p - mean).transpose();
  covariance /= static_cast<double>(points.size());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance, Eigen::EigenvaluesOnly);
  return eigen.eigenvalues()(1) > 1e-6 * h * h;
}

/// Six fine DOFs (3 · node + component) whose pinning removes the rigid motions of the nodes: node a (the first)
/// entirely; at b, the farthest node from a, the two components other than the largest of b − a; at c, the node
/// farthest from the line ab, the component along the largest coordinate of the normal (b − a) × (c − a).
std::vector<Eigen::Index> rigid_pins(const std::vector<Eigen::Vector3d>& nodes) {
  FRAMESIM_CHECK(nodes.size() >= 3, "relaxed stiffness: {} nodes", nodes.size());
  const std::size_t a = 0;
  std::size_t b = 0;
  for (std::size_t n = 0; n < nodes.size(); ++n)
    if ((nodes[n] - nodes[a]).squaredNorm() > (nodes[b] - nodes[a]).squaredNorm())
      b = n;
  const Eigen::Vector3d axis = (nodes[b] - nodes[a]).normalized();
  std::size_t c = 0;
  double farthest = -1.0;
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    const double d = axis.cross(nodes[n] - nodes[a]).squaredNorm();
    if (d > farthest) {
      farthest = d;
      c = n;
    }
  }
  FRAMESIM_CHECK(farthest > 0.0, "relaxed stiffness: the object's nodes lie on one line");
  int k = 0;
  axis.cwiseAbs().maxCoeff(&k);
  int m = 0;
  axis.cross(nodes[c] - nodes[a]).cwiseAbs().maxCoeff(&m);
  std::vector<Eigen::Index> pins;
  const auto dof = [](std::size_t n, int component) { return static_cast<Eigen::Index>(3 * n) + component; };
  for (int i = 0; i < 3; ++i)
    pins.push_back(dof(a, i));
  for (int i = 0; i < 3; ++i)
    if (i != k)
      pins.push_back(dof(b, i));
  pins.push_back(dof(c, m));
  return pins;
}

} // namespace

/// M += the Hessian of Σ_e ½ V_e ε:C_e:ε over the rigid elements, ε = sym(G) and G(r, c) the change of the region
/// frame's coefficient Q(r, c), c < 3, DOF frame·dofs + 3 + r·M + c: V (λ δ_rc δ_st + μ (δ_rs δ_ct + δ_rt δ_cs)).
/// Translations and rotations (skew G) cost exactly nothing.
void add_rigid_elements(kinematics::FrameType type, const std::vector<RigidElement>& elements, Eigen::MatrixXd& M) {
  const int dofs = kinematics::dof_count(type);
  const int monomials = kinematics::monomial_count(type);
  FRAMESIM_CHECK(elements.empty() || monomials >= 3, "rigid elements of a frame type without linear coefficients");
  for (const RigidElement& e : elements) {
    FRAMESIM_CHECK(e.frame >= 0 && (e.frame + 1) * static_cast<Eigen::Index>(dofs) <= M.rows(),
                   "a rigid element of frame {} among {} DOFs", e.frame, M.rows());
    const constitutive::LameParameters lame = constitutive::lame_parameters(e.E, e.nu);
    const auto dof = [&](int r, int c) { return static_cast<Eigen::Index>(e.frame) * dofs + 3 + r * monomials + c; };
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c)
        for (int s = 0; s < 3; ++s)
          for (int t = 0; t < 3; ++t) {
            const double h = lame.lambda * (r == c && s == t ? 1.0 : 0.0) +
                             lame.mu * ((r == s && c == t ? 1.0 : 0.0) + (r == t && c == s ? 1.0 : 0.0));
            if (h != 0.0)
              M(dof(r, c), dof(s, t)) += e.volume * h;
          }
  }
}

RelaxedStiffness relaxed_stiffness(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   const material::MaterialImage& material,
                                   const shape_functions::ShapeFunctions& shape_functions,
                                   const RelaxationOptions& options) {
  if (!(options.rigid_stiffening > 0.0) || !std::isfinite(options.rigid_stiffening))
    throw InputError(fmt::format("{}: rigid_stiffening = {}: must be a finite number > 0 (1 = off)", options.where,
                                 options.rigid_stiffening));
  FRAMESIM_CHECK(shape_functions.grid.dims == material.grid.dims,
                 "shape functions on a {}x{}x{} grid, material on {}x{}x{}", shape_functions.grid.dims.x(),
                 shape_functions.grid.dims.y(), shape_functions.grid.dims.z(), material.grid.dims.x(),
                 material.grid.dims.y(), material.grid.dims.z());
  return relaxed_stiffness(
      type, frame_rest_positions,
      voxel_fine_model(type, frame_rest_positions, material, shape_functions, options.rigid_stiffening), options);
}

RelaxedStiffness relaxed_stiffness(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   FineModel model, const RelaxationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const auto phase = [&](const char* what) {
    logger().debug("relaxed stiffness: {} after {:.3f} s", what, seconds_since(start));
  };
  const int dofs = kinematics::dof_count(type);
  const auto coarse = static_cast<Eigen::Index>(frame_rest_positions.size()) * dofs;
  FRAMESIM_CHECK(options.fixed_dofs.empty() || options.fixed_dofs.size() == static_cast<std::size_t>(coarse),
                 "{} fixed-DOF flags for {} DOFs", options.fixed_dofs.size(), coarse);
  const auto fine = static_cast<Eigen::Index>(3 * model.nodes.size());
  FRAMESIM_CHECK(model.K.rows() == fine && model.D.size() == fine && model.Phi.rows() == fine &&
                     model.Phi.cols() == coarse && model.region_of.size() == model.nodes.size() && model.locate,
                 "relaxed stiffness: an inconsistent fine model ({} nodes)", model.nodes.size());
  Eigen::SparseMatrix<double> K = std::move(model.K);
  const Eigen::VectorXd& D = model.D;
  const Eigen::SparseMatrix<double>& Phi = model.Phi;
  const Eigen::SparseMatrix<double> DPhi = D.asDiagonal() * Phi; // the constraints' transpose, Cᵀ
  const Eigen::MatrixXd G = Eigen::MatrixXd(Eigen::SparseMatrix<double>(Phi.transpose() * DPhi));

  // The fluctuation v = u − Φq is zero on the held nodes (those of rigid regions: a fixed or driven region frame
  // holds its region's fine field exactly) and D-orthogonal to the frames' space elsewhere. Without held nodes
  // that fix a rigid motion, six DOFs are held instead (all of node a, the two components of node b across ab,
  // the component of node c along the normal of abc): the orthogonality already excludes the rigid motions from
  // v, so this only removes six of its 3N − 6 freedoms.
  auto data = std::make_unique<RelaxedField::Data>();
  data->locate = model.locate;
  data->fine = fine;
  data->coarse = coarse;
  std::vector<std::uint8_t> held_dof(static_cast<std::size_t>(fine), 0);
  std::vector<Eigen::Vector3d> held_positions;
  std::vector<std::uint8_t> region_frame(frame_rest_positions.size(), 0);
  for (std::size_t n = 0; n < model.nodes.size(); ++n)
    if (const std::int32_t owner = model.region_of[n]; owner >= 0) {
      held_positions.push_back(model.nodes[n]);
      held_dof[3 * n] = held_dof[3 * n + 1] = held_dof[3 * n + 2] = 1;
      region_frame[static_cast<std::size_t>(owner)] = 1;
    }
  const double spacing = std::cbrt(D.mean()); // about the node spacing: D holds each node's share of the volume
  if (!anchors_rigid_motion(held_positions, spacing))
    for (const Eigen::Index d : rigid_pins(model.nodes))
      held_dof[static_cast<std::size_t>(d)] = 1;
  data->free_of.assign(static_cast<std::size_t>(fine), -1);
  for (Eigen::Index d = 0; d < fine; ++d)
    if (held_dof[static_cast<std::size_t>(d)] == 0)
      data->free_of[static_cast<std::size_t>(d)] = data->free++;
  const Eigen::Index free = data->free;
  FRAMESIM_CHECK(free > 0, "relaxed stiffness: every node is held");

  // K_FF, (KΦ)_F and (DΦ)_F.
  const Eigen::SparseMatrix<double> Kfull = K.selfadjointView<Eigen::Lower>();
  const Eigen::SparseMatrix<double> KPhi = Kfull * Phi;
  Eigen::MatrixXd PhiKPhi = Eigen::MatrixXd(Eigen::SparseMatrix<double>(Phi.transpose() * KPhi));
  add_rigid_elements(type, model.rigid_elements, PhiKPhi);
  Eigen::SparseMatrix<double> Kff(free, free);
  {
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(K.nonZeros()));
    for (Eigen::Index col = 0; col < K.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(K, col); it; ++it) {
        const Eigen::Index r = data->free_of[static_cast<std::size_t>(it.row())];
        const Eigen::Index c = data->free_of[static_cast<std::size_t>(it.col())];
        if (r >= 0 && c >= 0)
          entries.emplace_back(r, c, it.value());
      }
    K = {};
    Kff.setFromTriplets(entries.begin(), entries.end());
  }
  Eigen::SparseMatrix<double> select(free, fine); // picks the free rows
  {
    std::vector<Eigen::Triplet<double>> ones;
    for (Eigen::Index d = 0; d < fine; ++d)
      if (data->free_of[static_cast<std::size_t>(d)] >= 0)
        ones.emplace_back(data->free_of[static_cast<std::size_t>(d)], d, 1.0);
    select.setFromTriplets(ones.begin(), ones.end());
  }
  data->H = select * KPhi;
  data->DPhiF = select * DPhi;

  // One BLAS thread for the factorisation and the blocked solves: OpenBLAS's own threads, besides TBB's, made them
  // 12× slower on a loaded 2-core machine (34 s against 2.8 s on the micro-structure beam).
  const int blas = solve::blas_threads();
  solve::set_blas_threads(1);
  struct RestoreBlas {
    int threads;
    ~RestoreBlas() {
      if (threads > 0)
        solve::set_blas_threads(threads);
    }
  } restore{blas};
  data->llt.analyzePattern(Kff);
  require_memory(fmt::format("the relaxed stiffness's factor of the fine model ({} free DOFs)", free),
                 data->llt.planned_factor_bytes(), RELAXED_ADVICE);
  data->llt.factorize(Kff);
  FRAMESIM_CHECK(data->llt.info() == Eigen::Success,
                 "relaxed stiffness: the fine stiffness of the free nodes ({} DOFs) does not factorise", free);
  phase("factorised");
  RelaxedStiffness result;
  result.nodes = model.nodes.size();
  result.element = model.element;
  result.fine_dofs = static_cast<std::size_t>(fine);
  result.factor_entries = static_cast<std::size_t>(data->llt.cholmod().lnz);

  // The independent constraints: a D-orthonormal basis of the frames' space on the free nodes. DOFs of different
  // units are scaled first, s = diag(G_F)^(-1/2): s G_F s = U Σ Uᵀ, B = s U_k Σ_k^(-1/2), dropping the directions of
  // Σ below DEPENDENT_TOLERANCE of the largest (frames dependent at the voxel resolution, or with no free node).
  const auto independent = [&](const Eigen::MatrixXd& gram, Eigen::Index& dropped) {
    const Eigen::VectorXd scale =
        gram.diagonal().cwiseMax(std::numeric_limits<double>::min()).cwiseSqrt().cwiseInverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(scale.asDiagonal() * gram * scale.asDiagonal());
    FRAMESIM_CHECK(eigen.info() == Eigen::Success, "relaxed stiffness: no eigen-decomposition of a Gram matrix");
    const double largest = eigen.eigenvalues().maxCoeff();
    dropped = 0;
    while (dropped < gram.rows() && eigen.eigenvalues()(dropped) <= DEPENDENT_TOLERANCE * largest)
      ++dropped;
    return std::pair{eigen, scale};
  };
  // The constrained directions of the frames' DOFs, the columns of E (dofs × m): every DOF of a free frame without
  // a rigid region. A frame that owns one has its affine part set by the region's held nodes (x = Φq there
  // exactly) and its quadratic part held at zero below; prescribed frames cannot move to meet a constraint. The
  // exact fine field, rigid on the regions, is then always in the space: its region frames' coefficients are its
  // motion on the regions, the others' its projection.
  std::vector<Eigen::VectorXd> directions;
  std::vector<Eigen::Index> region_frames;
  for (std::size_t frame = 0; frame < frame_rest_positions.size(); ++frame) {
    const auto base = static_cast<Eigen::Index>(frame) * dofs;
    if (region_frame[frame] != 0) {
      region_frames.push_back(base);
      continue;
    }
    if (!options.fixed_dofs.empty() && options.fixed_dofs[static_cast<std::size_t>(base)] != 0)
      continue; // prescribed: its DOFs cannot take part in a constraint
    for (int k = 0; k < dofs; ++k)
      directions.push_back(Eigen::VectorXd::Unit(coarse, base + k));
  }
  Eigen::MatrixXd E(coarse, static_cast<Eigen::Index>(directions.size()));
  for (std::size_t k = 0; k < directions.size(); ++k)
    E.col(static_cast<Eigen::Index>(k)) = directions[k];
  const Eigen::Index constrained = E.cols();
  Eigen::Index dropped_free = 0;
  const Eigen::SparseMatrix<double> PhiF = select * Phi;
  const Eigen::MatrixXd gram_F = Eigen::MatrixXd(Eigen::SparseMatrix<double>(data->DPhiF.transpose() * PhiF));
  const Eigen::MatrixXd gram_constraints = E.transpose() * gram_F * E;
  Eigen::Index kept = 0;
  data->B = Eigen::MatrixXd::Zero(coarse, 0);
  if (constrained > 0) { // none when every frame is a region frame or prescribed
    const auto [gram_free, scale_free] = independent(gram_constraints, dropped_free);
    kept = constrained - dropped_free;
    data->B = E * scale_free.asDiagonal() * gram_free.eigenvectors().rightCols(kept) *
              gram_free.eigenvalues().tail(kept).cwiseSqrt().cwiseInverse().asDiagonal();
  }

  // K_c = Φᵀ K Φ − Hᵀ K_FF⁻¹ H + Wᵀ S'⁻¹ W, W = C' K_FF⁻¹ H, S' = C' K_FF⁻¹ C'ᵀ, by blocks of right-hand sides.
  data->W.resize(kept, coarse);
  // With parts, the solves are kept: the fluctuation of every frame DOF on the free DOFs is then
  // X_F = K_FF⁻¹ (−H + C'ᵀ S'⁻¹ W) = −Y + Z S'⁻¹ W with Y = K_FF⁻¹ H and Z = K_FF⁻¹ C'ᵀ, without solving again.
  const bool keep = !model.parts.empty();
  // Dense fields of the fine DOFs: the solves' blocks, and with parts the fields of every frame DOF and constraint.
  require_memory(fmt::format("the relaxed stiffness's fine fields ({} free DOFs x {} frame DOFs)", free, coarse),
                 8.0 * static_cast<double>(free) *
                     (3.0 * SOLVE_BLOCK + (keep ? static_cast<double>(coarse + kept) : 0.0)),
                 RELAXED_ADVICE);
  Eigen::MatrixXd Yall, Zall;
  if (keep) {
    Yall.resize(free, coarse);
    Zall.resize(free, kept);
  }
  // Y = K_FF⁻¹ H = Φ_F + K_FF⁻¹ K_FH Φ_H, since H = K_FF Φ_F + K_FH Φ_H. Only the columns of Φ with an entry on a
  // held DOF (the region frames', or the frames that reach the six pins) need a solve; every other column is Φ_F
  // itself, and its column of ΦᵀKΦ − Hᵀ Y is zero up to round-off (the rigid elements' term aside): the least-energy
  // fine field of such a DOF, without the projection constraint, is that DOF's own skinned field.
  std::vector<Eigen::Index> reaching, inner;
  {
    std::vector<std::uint8_t> reaches(static_cast<std::size_t>(coarse), 0);
    for (Eigen::Index col = 0; col < Phi.outerSize(); ++col)
      for (Eigen::SparseMatrix<double>::InnerIterator it(Phi, col); it; ++it)
        if (held_dof[static_cast<std::size_t>(it.row())] != 0 && it.value() != 0.0)
          reaches[static_cast<std::size_t>(it.col())] = 1;
    for (Eigen::Index j = 0; j < coarse; ++j)
      (reaches[static_cast<std::size_t>(j)] != 0 ? reaching : inner).push_back(j);
  }
  const auto block = static_cast<std::size_t>(SOLVE_BLOCK);
  for (std::size_t first = 0; first < reaching.size(); first += block) {
    const auto columns =
        std::span<const Eigen::Index>(reaching).subspan(first, std::min(block, reaching.size() - first));
    Eigen::MatrixXd rhs(free, static_cast<Eigen::Index>(columns.size()));
    for (std::size_t k = 0; k < columns.size(); ++k)
      rhs.col(static_cast<Eigen::Index>(k)) = data->H.col(columns[k]);
    const Eigen::MatrixXd Y = data->llt.solve(rhs);
    const Eigen::MatrixXd HtY = data->H.transpose() * Y;
    const Eigen::MatrixXd WY = data->constrain(Y);
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const Eigen::Index j = columns[k];
      PhiKPhi.col(j) -= HtY.col(static_cast<Eigen::Index>(k));
      data->W.col(j) = WY.col(static_cast<Eigen::Index>(k));
      if (keep)
        Yall.col(j) = Y.col(static_cast<Eigen::Index>(k));
    }
  }
  if (!inner.empty()) { // Y = Φ_F: sparse products, no solve
    const Eigen::MatrixXd HtPhi = Eigen::MatrixXd(Eigen::SparseMatrix<double>(data->H.transpose() * PhiF));
    const Eigen::MatrixXd WPhi = data->B.transpose() * gram_F;
    for (const Eigen::Index j : inner) {
      PhiKPhi.col(j) -= HtPhi.col(j);
      data->W.col(j) = WPhi.col(j);
      if (keep)
        Yall.col(j) = PhiF.col(j);
    }
  }
  Eigen::MatrixXd S(kept, kept);
  for (Eigen::Index first = 0; first < kept; first += SOLVE_BLOCK) {
    const Eigen::Index width = std::min(SOLVE_BLOCK, kept - first);
    const Eigen::MatrixXd Z = data->llt.solve(Eigen::MatrixXd(data->DPhiF * data->B.middleCols(first, width)));
    S.middleCols(first, width) = data->constrain(Z);
    if (keep)
      Zall.middleCols(first, width) = Z;
  }
  logger().debug("relaxed stiffness: {} of {} frame DOFs reach a held node, {} constraint solves", reaching.size(),
                 coarse, kept);
  phase("solved");
  data->S.compute(0.5 * (S + S.transpose()));
  FRAMESIM_CHECK(kept == 0 || data->S.info() == Eigen::Success,
                 "relaxed stiffness: the constraints' compliance ({0}x{0}) is not positive definite", kept);
  Eigen::MatrixXd Kc = PhiKPhi + data->W.transpose() * data->S.solve(data->W);

  // Directions of the frames' DOFs that move no node at all have no energy and no load: a stiffness of the mean
  // (scaled) diagonal holds them at zero, so that the total energy stays positive definite.
  Eigen::Index dropped = 0;
  const auto [gram, scale] = independent(G, dropped);
  result.dependent_directions = static_cast<std::size_t>(dropped);
  if (dropped > 0) {
    const Eigen::MatrixXd held = scale.cwiseInverse().asDiagonal() * gram.eigenvectors().leftCols(dropped);
    const double stiffness = (scale.asDiagonal() * Kc * scale.asDiagonal()).diagonal().mean();
    Kc += stiffness * held * held.transpose();
  }
  // A region frame's quadratic coefficients are the model's to hold at rest (RelaxedStiffness::held_dofs).
  const int monomials = kinematics::monomial_count(type);
  result.held_dofs.assign(static_cast<std::size_t>(coarse), 0);
  for (const Eigen::Index base : region_frames)
    for (int r = 0; r < 3; ++r)
      for (int c = 3; c < monomials; ++c)
        result.held_dofs[static_cast<std::size_t>(base + 3 + r * monomials + c)] = 1;
  Kc = 0.5 * (Kc + Kc.transpose()).eval();
  phase("condensed");
  logger().debug("relaxed stiffness: {} of {} fine DOFs free, {} of {} constraints independent", free, fine, kept,
                 coarse);
  result.matrix = Kc.sparseView(0.0, 0.0);
  result.matrix.makeCompressed();
  if (result.dependent_directions > 0)
    logger().info("{}: the frames' basis is dependent at the voxel resolution in {} of {} directions (held at zero)",
                  options.where, result.dependent_directions, coarse);
  data->Phi = Phi;
  if (!model.parts.empty()) {
    Yall *= -1.0;
    if (kept > 0)
      Yall.noalias() += Zall * data->S.solve(data->W);
    Zall = {};
    result.parts = relaxed_parts(*data, type, std::move(model.parts), model.rigid_elements, Kc, Yall);
    data->node_part = std::move(model.node_part);
    data->rest_turned = data->fluctuation(turned_copies(type, kinematics::rest_dofs(type, frame_rest_positions)));
    phase("parts");
  }
  result.field = std::make_shared<const RelaxedField>(std::move(data));
  return result;
}

} // namespace framesim::energy
