#pragma once
/// Contact between the surfaces of different bodies: IPC's point–triangle barrier.
#include <array>
#include <cstdint>
#include <mutex>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/contact/contact_surface.hpp"
#include "framesim/contact/obstacle_contact_energy.hpp"
#include "framesim/contact/point_hessian_assembler.hpp"
#include "framesim/contact/point_triangle_distance.hpp"
#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/energy_term.hpp"

namespace framesim::contact {

/// E(q) = κ Σ_{(A,B) ∈ pairs} [ Σ_{p ∈ A} Σ_{t ∈ B} a_p b(d(x_p, t)) + Σ_{p ∈ B} Σ_{t ∈ A} a_p b(d(x_p, t)) ]
///        + κ Σ_{(A,B)} Σ_{e ∈ A} Σ_{f ∈ B} w_ef m(c_ef) b(d(e, f)):
/// the IPC barrier (contact/barrier.hpp; Li et al. 2020, eq. 6) on the unsigned distance d (point_triangle_distance())
/// from each collision point x_p of one body to each surface triangle t of the other, weighted by the point's area
/// a_p as in ObstacleContactEnergy, and on the distance between each edge e of one surface and each edge f of the
/// other (edge_edge_distance()), weighted by the mean area w_ef of the four endpoints and IPC's parallel-edge
/// mollifier m(c) = (2 − c/ε×) c/ε× for c = |e × f|² < ε× = 10⁻³ |e|²|f|² at rest (1 above), without which d has a
/// kink where edges turn parallel; only pairs closer than d̂ contribute. The edge term keeps edges from crossing
/// between collision points. q is the stacked DOF vector of all bodies (total_dofs entries), body i's DOFs at
/// surfaces[i].dof_offset.
///
/// Gradient: per active pair the 12 derivatives over [x_p, x_a, x_b, x_c] (or [e₀, e₁, f₀, f₁]), mapped by the
/// points' Jacobians. Hessian: per active pair J_pairᵀ K J_pair with K = κ a_p (b'' ∇d ∇dᵀ + b' ∇²d) (and the
/// mollifier's product rule for edges), 12×12, projected to PSD (b' < 0 makes the ∇²d part indefinite) in the
/// subspace orthogonal to common translations of the corners its closest region involves, so Newton's direction is
/// a descent one; the point–point blocks are assembled as Jᵀ (K J) (PointHessianAssembler). Pairs are found by
/// uniform hash grids over the triangles' and edges' boxes inflated by d̂ (BoxHashGrid), near-linear in #points +
/// #triangles + #edges, kept as a Verlet list while the points move less than its margin. max_step() is the
/// continuous collision bound of the line search (conservative advancement on every pair whose swept boxes come
/// within d̂), so no iterate moves a point through a triangle or an edge through an edge.
class BodyContactEnergy final : public energy::EnergyTerm {
public:
  /// `surfaces`: the bodies, all with the same frame type, areas matching points, triangle indices in range, DOF
  /// ranges [dof_offset, dof_offset + points.map.dof_count()) disjoint, within [0, total_dofs) and aligned to whole
  /// frames. `pairs`: unordered body index pairs that collide (i != j; duplicates merged). `parameters`: d̂ and κ
  /// > 0 are used, friction_smoothing is unused for now. Violations throw InternalError (the scene layer validates
  /// user values).
  /// `edge_edge`: include the edge–edge barrier (off: point–triangle only). It is off by default because Newton
  /// stalls with it on face-to-face voxel surfaces (parallel lattices): see docs/design/011-contact.md.
  BodyContactEnergy(std::vector<ContactSurface> surfaces, Eigen::Index total_dofs,
                    std::vector<std::pair<int, int>> pairs, ContactParameters parameters, bool edge_edge = false);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_total_dofs; }
  /// E(q), joules; +inf when a point is on a triangle of the other body (d = 0). Non-finite q gives NaN here, NaN
  /// gradients and Hessian values and a zero max_step() (so the solver reports it); forces() and min_distance()
  /// require finite q (InternalError).
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  /// Fixed, independent of q: dense blocks between the (point-influencing) frames of the two bodies of every
  /// colliding pair, and within a body every frame pair that shares a triangle or a collision point.
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  /// The PSD-projected Hessian's values (`tangent` is ignored: the pair blocks are always projected).
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  /// Largest α ∈ [0, 1] such that every point–triangle pair keeps, along the straight motion q + α' dq,
  /// α' ∈ [0, α], a distance >= min(CCD_SEPARATION · d₀, d̂), d₀ its distance at q (pairs starting farther than
  /// 10 d̂ may come as close as d̂, where the barrier is still zero): conservative advancement with the bound
  /// |Δd| <= (|dx_p| + max_i |dx_i|) Δα on every pair whose swept boxes come within d̂. Long sweeps are cut into
  /// sub-steps about four triangle boxes long (at most 16), broad-phased in order, so the cost stays near-linear.
  /// 0 when a pair starts at distance 0.
  [[nodiscard]] double max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const override;

  /// The exact Hessian, pair blocks not projected (same pattern as hessian()): for derivative tests and
  /// diagnostics, not for Newton (indefinite).
  [[nodiscard]] Eigen::SparseMatrix<double> unprojected_hessian(const Eigen::VectorXd& q) const;

  /// Smallest point–triangle distance over all colliding body pairs (metres), looking only at pairs closer than
  /// `range` (metres > 0; pairs farther report as +inf, so +inf when none is within range). An infinite `range`
  /// checks every pair: O(#points · #triangles).
  [[nodiscard]] double min_distance(const Eigen::VectorXd& q, double range) const;
  /// min_distance() within d̂.
  [[nodiscard]] double min_distance(const Eigen::VectorXd& q) const { return min_distance(q, m_parameters.dhat); }

  /// Contact forces at a state.
  struct Forces {
    /// #bodies × #points of the body, N: −∂E/∂x_p, the point's own barrier forces plus its share as a triangle
    /// vertex of the other body's points.
    std::vector<std::vector<Eigen::Vector3d>> on_points;
    std::vector<Eigen::Vector3d> totals; ///< #bodies, N: the sum over the body's points
    std::int64_t active = 0;             ///< point–triangle pairs closer than d̂
    std::int64_t active_edges = 0;       ///< edge–edge pairs closer than d̂
  };
  /// The forces at `q` (Σ totals = 0: action and reaction).
  [[nodiscard]] Forces forces(const Eigen::VectorXd& q) const;

  /// A point–triangle pair within d̂ at a state, with what lagged friction needs of it.
  struct ActivePair {
    std::int32_t point_body = 0, point = 0, triangle_body = 0, triangle = 0;
    double distance = 0.0;                             ///< metres
    double normal_force = 0.0;                         ///< λ = −κ a_p b'(d), N
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit, from the triangle's closest point to the point
    /// Of the closest point on the triangle (Σ = 1), exactly zero on the vertices the closest region leaves out.
    Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  };
  /// Every pair closer than d̂ at `q` (finite), in a deterministic order.
  [[nodiscard]] std::vector<ActivePair> active_pairs(const Eigen::VectorXd& q) const;
  /// A cleared assembler of point–point Hessian blocks into this term's frame numbering (workspace, not
  /// thread-safe; for terms that share the pattern: BodyFrictionEnergy).
  [[nodiscard]] PointHessianAssembler& assembler() const;
  /// The block pattern of hessian_pattern() and the stacked frame index of each body's frame 0 (for terms that
  /// share the pattern: BodyFrictionEnergy).
  [[nodiscard]] const energy::BlockPattern& block_pattern() const { return m_pattern; }
  [[nodiscard]] const std::vector<std::int32_t>& frame_offsets() const { return m_frame_offsets; }

  [[nodiscard]] const std::vector<ContactSurface>& surfaces() const { return m_surfaces; }
  [[nodiscard]] const std::vector<std::pair<int, int>>& pairs() const { return m_pairs; }
  [[nodiscard]] const ContactParameters& parameters() const { return m_parameters; }
  [[nodiscard]] bool edge_edge() const { return m_edge_edge; }

private:
  /// A point of one body close to a triangle of another.
  struct Candidate {
    std::int32_t point_body = 0;
    std::int32_t point = 0;
    std::int32_t triangle_body = 0;
    std::int32_t triangle = 0;
    double distance = 0.0;                                  ///< metres
    PointTriangleRegion region = PointTriangleRegion::FACE; ///< of the closest point
    /// How many pairs of the point share this one's closest feature (merged(): a vertex or an edge shared by several
    /// triangles); their distances are one function of the same coordinates, so one evaluation serves all.
    std::int32_t multiplicity = 1;
  };
  using Positions = std::vector<std::vector<Eigen::Vector3d>>; ///< #bodies × #points, metres
  /// An edge of one body's surface close to an edge of another's (body_a < body_b).
  struct EdgeCandidate {
    std::int32_t body_a = 0, edge_a = 0, body_b = 0, edge_b = 0;
    double distance = 0.0; ///< metres
  };
  /// κ w m(c) b(d) of an edge pair and its derivatives over [a0, a1, b0, b1] (edge_terms()).
  struct EdgeTerms {
    double value = 0.0;
    Eigen::Matrix<double, 12, 1> gradient = Eigen::Matrix<double, 12, 1>::Zero();
    Eigen::Matrix<double, 12, 12> hessian = Eigen::Matrix<double, 12, 12>::Zero();
  };

  [[nodiscard]] Positions positions(const Eigen::VectorXd& q) const;
  /// The point–triangle pairs closer than `range` (finite, > 0), sorted (point body, point, triangle body,
  /// triangle) so that sums over them are deterministic: from the neighbourhood (below) when it covers `range`
  /// at `x`, else by a fresh broad phase.
  [[nodiscard]] std::vector<Candidate> close_pairs(const Positions& x, double range) const;
  /// `pairs` (close_pairs() order) with the pairs of one point whose closest features coincide (the same vertex
  /// or edge of the other surface, reached through different triangles) merged into one of that multiplicity, the
  /// one of the lowest triangle index kept. The energy still counts every pair.
  [[nodiscard]] std::vector<Candidate> merged(std::vector<Candidate> pairs) const;
  /// The same by a fresh broad phase (hash grid over the triangles' boxes inflated by `range`).
  [[nodiscard]] std::vector<Candidate> broad_phase_pairs(const Positions& x, double range) const;
  /// Rebuilds the neighbourhood at `x` when it is invalid or outdated (caller holds the mutex); true when rebuilt
  /// (the candidates' distances are then those at `x`).
  bool update_neighbourhood(const Positions& x) const;
  /// Edge pairs closer than `range`, sorted; from the neighbourhood when `range` <= d̂.
  [[nodiscard]] std::vector<EdgeCandidate> close_edge_pairs(const Positions& x, double range) const;
  /// The same by a fresh broad phase over the edges' boxes (swept by `dx` when given) inflated by `range`.
  [[nodiscard]] std::vector<EdgeCandidate> broad_phase_edge_pairs(const Positions& x, double range,
                                                                  const Positions* dx = nullptr) const;
  /// The endpoints of an edge pair: a0, a1, b0, b1.
  [[nodiscard]] std::array<const Eigen::Vector3d*, 4> edge_vertices(const Positions& x, const EdgeCandidate& c) const;
  /// The barrier of one edge pair (mollified for near-parallel edges), with its derivatives to `order` (0..2).
  [[nodiscard]] EdgeTerms edge_terms(const Positions& x, const EdgeCandidate& c, int order) const;
  /// Largest displacement of any collision point between the neighbourhood's reference positions and `x`.
  [[nodiscard]] double displacement_since_reference(const Positions& x) const;
  /// The vertices of a pair: x_p, x_a, x_b, x_c.
  [[nodiscard]] std::array<const Eigen::Vector3d*, 4> vertices(const Positions& x, const Candidate& c) const;
  /// ∂E/∂[x_p, x_a, x_b, x_c] of each close pair (12 each), in close_pairs() order.
  [[nodiscard]] std::vector<Eigen::Matrix<double, 12, 1>> pair_gradients(const Positions& x,
                                                                         const std::vector<Candidate>& pairs) const;
  /// The Hessian's block values (m_pattern layout) into m_blocks, PSD-projected pair blocks when `project`;
  /// false when no pair is active (all zero).
  bool hessian_blocks(const Eigen::VectorXd& q, bool project) const;
  [[nodiscard]] Eigen::SparseMatrix<double> assembled_hessian(const Eigen::VectorXd& q, bool project) const;

  std::vector<ContactSurface> m_surfaces;
  Eigen::Index m_total_dofs = 0;
  std::vector<std::pair<int, int>> m_pairs; ///< sorted (i < j), unique
  bool m_edge_edge = false;
  std::vector<std::vector<std::array<std::int32_t, 2>>> m_edges; ///< per body, its triangles' edges (sorted, unique;
                                                                 ///< empty without the edge–edge term)
  std::vector<std::vector<double>> m_edge_rest_squared;          ///< per body and edge, |e|² at rest, m²
  std::vector<std::pair<int, int>> m_ordered_pairs; ///< (point body, triangle body), both directions of m_pairs
  ContactParameters m_parameters;
  int m_frame_dofs = 0;                      ///< n, DOFs per frame
  std::vector<std::int32_t> m_frame_offsets; ///< #bodies, global index of each body's frame 0
  energy::BlockPattern m_pattern;
  std::vector<std::int32_t> m_positions;     ///< block value → index in the assembled pattern
  mutable std::vector<double> m_blocks;      ///< workspace: block values
  mutable PointHessianAssembler m_assembler; ///< workspace of hessian_blocks() and assembler()

  /// A Verlet list: the pairs closer than d̂ + 2·margin at the reference positions. While no collision point has
  /// moved by `margin` or more since, every pair closer than d̂ is among them (d changes by at most the point's
  /// plus the fastest vertex's displacement), so evaluations (value, gradient, Hessian, line-search trials and
  /// step bounds within the margin) filter this list instead of rebuilding the hash grid.
  struct Neighbourhood {
    bool valid = false;
    Positions reference;
    double margin = 0.0; ///< metres
    std::vector<Candidate> candidates;
    std::vector<EdgeCandidate> edge_candidates;
  };
  mutable std::mutex m_neighbourhood_mutex;
  mutable Neighbourhood m_neighbourhood;
};

} // namespace framesim::contact
