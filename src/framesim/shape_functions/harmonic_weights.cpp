#include "framesim/shape_functions/harmonic_weights.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <deque>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/shape_functions/normalization.hpp"
#include "framesim/shape_functions/top_k.hpp"
#include "framesim/shape_functions/voronoi_weights.hpp"

namespace framesim::shape_functions {

double harmonic_face_conductance(double e_a, double e_b, bool a_rigid) {
  if (a_rigid)
    return 2.0 * e_b;
  return 2.0 * e_a * e_b / (e_a + e_b);
}

namespace {

constexpr std::array<std::array<int, 3>, 6> FACE_OFFSETS{
    {{{1, 0, 0}}, {{-1, 0, 0}}, {{0, 1, 0}}, {{0, -1, 0}}, {{0, 0, 1}}, {{0, 0, -1}}}};

/// Right-hand-side memory per block of frames: at most this many doubles for B and X together.
constexpr std::int64_t BLOCK_DOUBLES = std::int64_t{1} << 24;
constexpr std::int32_t MAX_BLOCK_FRAMES = 32;

std::string describe_voxel(const geometry::VoxelGrid& grid, std::int64_t v) {
  const Eigen::Vector3d c = grid.centre(v);
  const Eigen::Vector3i ijk = grid.coords(v);
  return fmt::format("voxel ({}, {}, {}) at ({:.4g}, {:.4g}, {:.4g}) m", ijk.x(), ijk.y(), ijk.z(), c.x(), c.y(),
                     c.z());
}

std::string frame_label(const placement::Frame& f, std::size_t i) {
  return f.name.empty() ? fmt::format("frame {}", i) : fmt::format("frame {} '{}'", i, f.name);
}

/// The Dirichlet problem shared by all frames: unknowns are the inside voxels that are no frame's seed.
class HarmonicSystem {
public:
  HarmonicSystem(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                 std::span<const std::int32_t> rigid_owners);

  [[nodiscard]] std::int64_t unknowns() const { return static_cast<std::int64_t>(m_voxel_of.size()); }
  [[nodiscard]] std::int64_t voxel_of(std::int64_t u) const { return m_voxel_of[static_cast<std::size_t>(u)]; }
  [[nodiscard]] std::int32_t source_owner(std::int64_t v) const { return m_source_owner[static_cast<std::size_t>(v)]; }
  [[nodiscard]] std::int64_t unknown_of(std::int64_t v) const { return m_unknown_of[static_cast<std::size_t>(v)]; }
  [[nodiscard]] double factor_seconds() const { return m_factor_seconds; }

  /// Weights of frames first ... first + count − 1 on the unknowns: #unknowns × count.
  [[nodiscard]] Eigen::MatrixXd solve(std::int32_t first, std::int32_t count) const;

private:
  std::int32_t m_frame_count = 0;
  std::vector<std::int32_t> m_source_owner; // #voxels: the frame whose seed the voxel is, or -1
  std::vector<std::int64_t> m_unknown_of;   // #voxels: unknown index, or -1 (outside or seed)
  std::vector<std::int64_t> m_voxel_of;     // #unknowns: voxel index
  // Conductances from each unknown to the seed voxels next to it, by frame (CSR over unknowns).
  std::vector<std::int64_t> m_coupling_start;
  std::vector<std::int32_t> m_coupling_frame;
  std::vector<double> m_coupling_value;
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>> m_llt;
  double m_factor_seconds = 0.0;
};

HarmonicSystem::HarmonicSystem(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                               std::span<const std::int32_t> rigid_owners)
    : m_frame_count(static_cast<std::int32_t>(frames.size())) {
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t n = grid.voxel_count();
  FRAMESIM_CHECK(m_frame_count > 0, "no frames");
  FRAMESIM_CHECK(rigid_owners.empty() || static_cast<std::int64_t>(rigid_owners.size()) == n,
                 "{} rigid owners for a grid of {} voxels", rigid_owners.size(), n);
  auto inside = [&](std::int64_t v) { return material.inside[static_cast<std::size_t>(v)] != 0; };

  // Sources: every seed voxel inside the object, owned by one frame.
  m_source_owner.assign(static_cast<std::size_t>(n), -1);
  std::deque<std::int64_t> queue;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].seed_voxels.empty())
      throw InputError(fmt::format("harmonic weights: {} has no seed voxel", frame_label(frames[i], i)));
    for (const std::int64_t v : frames[i].seed_voxels) {
      FRAMESIM_CHECK(v >= 0 && v < n, "{} has seed voxel {} outside the grid of {} voxels", frame_label(frames[i], i),
                     v, n);
      if (!inside(v))
        throw InputError(fmt::format("harmonic weights: {} has its source {} outside the object",
                                     frame_label(frames[i], i), describe_voxel(grid, v)));
      const std::int32_t owner = m_source_owner[static_cast<std::size_t>(v)];
      if (owner >= 0 && owner != static_cast<std::int32_t>(i))
        throw InputError(
            fmt::format("harmonic weights: {} is a source of both {} and {}; frame sources must not "
                        "overlap",
                        describe_voxel(grid, v),
                        frame_label(frames[static_cast<std::size_t>(owner)], static_cast<std::size_t>(owner)),
                        frame_label(frames[i], i)));
      if (owner < 0)
        queue.push_back(v);
      m_source_owner[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(i);
    }
  }
  if (!rigid_owners.empty())
    for (std::int64_t v = 0; v < n; ++v) {
      const std::int32_t r = rigid_owners[static_cast<std::size_t>(v)];
      FRAMESIM_CHECK(r < 0 || (inside(v) && m_source_owner[static_cast<std::size_t>(v)] == r),
                     "rigid voxel {} of frame {} is not one of its seed voxels", v, r);
    }

  auto neighbour = [&](std::int64_t v, int o, std::int64_t& u) {
    const auto& d = FACE_OFFSETS[static_cast<std::size_t>(o)];
    const Eigen::Vector3i ijk = grid.coords(v) + Eigen::Vector3i(d[0], d[1], d[2]);
    if (!grid.contains(ijk))
      return false;
    u = grid.index(ijk);
    return inside(u);
  };

  // Every inside voxel must be joined by faces to some source, or its part of the object has no solution.
  std::vector<char> reached(static_cast<std::size_t>(n), 0);
  for (const std::int64_t v : queue)
    reached[static_cast<std::size_t>(v)] = 1;
  while (!queue.empty()) {
    const std::int64_t v = queue.front();
    queue.pop_front();
    for (int o = 0; o < 6; ++o) {
      std::int64_t u = 0;
      if (neighbour(v, o, u) && !reached[static_cast<std::size_t>(u)]) {
        reached[static_cast<std::size_t>(u)] = 1;
        queue.push_back(u);
      }
    }
  }
  m_unknown_of.assign(static_cast<std::size_t>(n), -1);
  for (std::int64_t v = 0; v < n; ++v) {
    if (!inside(v))
      continue;
    if (!reached[static_cast<std::size_t>(v)])
      throw InputError(fmt::format("harmonic weights: {} is not connected to any frame: the object has a part "
                                   "without a frame; add a frame in every connected part",
                                   describe_voxel(grid, v)));
    if (m_source_owner[static_cast<std::size_t>(v)] < 0) {
      m_unknown_of[static_cast<std::size_t>(v)] = static_cast<std::int64_t>(m_voxel_of.size());
      m_voxel_of.push_back(v);
    }
  }

  // Assembly. Conductances are scaled by the largest E and the largest face-area-over-distance: O(1) entries.
  double e_max = 0.0;
  for (std::int64_t v = 0; v < n; ++v)
    if (inside(v))
      e_max = std::max(e_max, material.youngs_modulus[static_cast<std::size_t>(v)]);
  FRAMESIM_CHECK(e_max > 0.0, "no positive Young's modulus inside");
  const Eigen::Vector3d h = grid.spacing;
  const Eigen::Vector3d geometric(h.y() * h.z() / h.x(), h.x() * h.z() / h.y(), h.x() * h.y() / h.z());
  const Eigen::Vector3d face = geometric / geometric.maxCoeff();
  auto rigid = [&](std::int64_t v) { return !rigid_owners.empty() && rigid_owners[static_cast<std::size_t>(v)] >= 0; };

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(m_voxel_of.size() * 7);
  m_coupling_start.assign(m_voxel_of.size() + 1, 0);
  for (std::size_t u = 0; u < m_voxel_of.size(); ++u) {
    const std::int64_t v = m_voxel_of[u];
    const double e_v = material.youngs_modulus[static_cast<std::size_t>(v)] / e_max;
    FRAMESIM_CHECK(e_v > 0.0, "{} has Young's modulus {} Pa", describe_voxel(grid, v),
                   material.youngs_modulus[static_cast<std::size_t>(v)]);
    double diagonal = 0.0;
    for (int o = 0; o < 6; ++o) {
      std::int64_t w = 0;
      if (!neighbour(v, o, w))
        continue; // zero flux through the object's boundary
      const double e_w = material.youngs_modulus[static_cast<std::size_t>(w)] / e_max;
      const double c = face[o / 2] * harmonic_face_conductance(e_w, e_v, rigid(w));
      diagonal += c;
      const std::int64_t col = m_unknown_of[static_cast<std::size_t>(w)];
      if (col >= 0) {
        triplets.emplace_back(static_cast<int>(u), static_cast<int>(col), -c);
      } else {
        m_coupling_frame.push_back(m_source_owner[static_cast<std::size_t>(w)]);
        m_coupling_value.push_back(c);
      }
    }
    triplets.emplace_back(static_cast<int>(u), static_cast<int>(u), diagonal);
    m_coupling_start[u + 1] = static_cast<std::int64_t>(m_coupling_frame.size());
  }
  if (m_voxel_of.empty() || m_frame_count == 1)
    return; // every inside voxel is a source, or the one frame's weight is 1 everywhere

  const auto start = std::chrono::steady_clock::now();
  const auto size = static_cast<Eigen::Index>(m_voxel_of.size());
  Eigen::SparseMatrix<double> A(size, size);
  A.setFromTriplets(triplets.begin(), triplets.end());
  triplets = {};
  m_llt = std::make_unique<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>>();
  m_llt->analyzePattern(A);
  const cholmod_common& common = m_llt->cholmod();
  logger().debug("harmonic weights: {} unknowns, Cholesky factor of {:.4g} entries ({:.3g} GiB), {:.4g} Gflop", size,
                 common.lnz, common.lnz * 8.0 / (1024.0 * 1024.0 * 1024.0), common.fl * 1e-9);
  // Eigen's CHOLMOD wrapper uses 32-bit indices: a factor beyond 2³¹ entries (a 128³ grid: 2.1e9) cannot be built.
  if (common.status == CHOLMOD_TOO_LARGE || common.lnz >= static_cast<double>(std::numeric_limits<int>::max()))
    throw InputError(fmt::format("harmonic weights: the Cholesky factor of the {} unknowns would hold {:.3g} entries "
                                 "({:.3g} GiB), beyond the direct solver's 32-bit indices; use a coarser "
                                 "grid.voxel_size or \"shape_functions\": {{\"type\": \"voronoi\"}}",
                                 size, common.lnz, common.lnz * 8.0 / (1024.0 * 1024.0 * 1024.0)));
  m_llt->factorize(A);
  FRAMESIM_CHECK(m_llt->info() == Eigen::Success,
                 "harmonic weights: CHOLMOD failed on the conductance matrix of {} unknowns (status {})", size,
                 m_llt->cholmod().status);
  m_factor_seconds = seconds_since(start);
  logger().debug("harmonic weights: {} unknowns factorised in {:.3f} s", size, m_factor_seconds);
}

Eigen::MatrixXd HarmonicSystem::solve(std::int32_t first, std::int32_t count) const {
  const Eigen::Index size = unknowns();
  if (m_frame_count == 1)
    return Eigen::MatrixXd::Ones(size, count);
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(size, count);
  for (Eigen::Index u = 0; u < size; ++u)
    for (auto c = m_coupling_start[static_cast<std::size_t>(u)]; c < m_coupling_start[static_cast<std::size_t>(u) + 1];
         ++c) {
      const std::int32_t j = m_coupling_frame[static_cast<std::size_t>(c)] - first;
      if (j >= 0 && j < count)
        B(u, j) += m_coupling_value[static_cast<std::size_t>(c)];
    }
  if (size == 0)
    return B;
  Eigen::MatrixXd X = m_llt->solve(B);
  FRAMESIM_CHECK(X.allFinite(), "harmonic weights: the solve for frames {} ... {} is not finite", first,
                 first + count - 1);
  return X;
}

} // namespace

Eigen::MatrixXd harmonic_weight_fields(const material::MaterialImage& material,
                                       std::span<const placement::Frame> frames,
                                       std::span<const std::int32_t> rigid_owners) {
  const HarmonicSystem system(material, frames, rigid_owners);
  const auto frame_count = static_cast<std::int32_t>(frames.size());
  const std::int64_t n = material.grid.voxel_count();
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, frame_count);
  const Eigen::MatrixXd X = system.solve(0, frame_count);
  for (std::int64_t u = 0; u < system.unknowns(); ++u)
    W.row(system.voxel_of(u)) = X.row(u);
  for (std::int64_t v = 0; v < n; ++v)
    if (system.source_owner(v) >= 0)
      W(v, system.source_owner(v)) = 1.0;
  return W;
}

void harmonic_weights(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                      std::span<const std::int32_t> rigid_owners, ShapeFunctions& out) {
  const geometry::VoxelGrid& grid = material.grid;
  FRAMESIM_CHECK(out.grid.voxel_count() == grid.voxel_count(), "storage of {} voxels for a grid of {}",
                 out.grid.voxel_count(), grid.voxel_count());
  const auto frame_count = static_cast<std::int32_t>(frames.size());
  const HarmonicSystem system(material, frames, rigid_owners);
  const std::int64_t unknowns = system.unknowns();
  const auto k = static_cast<std::size_t>(out.influences);
  const std::int64_t n = grid.voxel_count();

  // Seed voxels: their own frame alone (interpolation, w_i(c_j) = δ_ij).
  for (std::int64_t v = 0; v < n; ++v) {
    const std::int32_t owner = system.source_owner(v);
    if (owner < 0)
      continue;
    const std::size_t s0 = out.slot(v, 0);
    std::fill_n(out.frames.begin() + static_cast<std::ptrdiff_t>(s0), k, -1);
    std::fill_n(out.weights.begin() + static_cast<std::ptrdiff_t>(s0), k, 0.0);
    out.frames[s0] = owner;
    out.weights[s0] = 1.0;
  }

  const auto block = static_cast<std::int32_t>(
      std::clamp<std::int64_t>(BLOCK_DOUBLES / std::max<std::int64_t>(2 * unknowns, 1), 1, MAX_BLOCK_FRAMES));
  Progress progress("harmonic weights", static_cast<std::size_t>(frame_count));
  for (std::int32_t first = 0; first < frame_count; first += block) {
    const std::int32_t count = std::min(block, frame_count - first);
    const Eigen::MatrixXd X = system.solve(first, count);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, unknowns, 4096),
                      [&](const tbb::blocked_range<std::int64_t>& r) {
                        for (std::int64_t u = r.begin(); u != r.end(); ++u) {
                          const std::size_t s0 = out.slot(system.voxel_of(u), 0);
                          auto frames_v = std::span(out.frames).subspan(s0, k);
                          auto weights_v = std::span(out.weights).subspan(s0, k);
                          for (std::int32_t j = 0; j < count; ++j) {
                            // The discrete maximum principle bounds w to [0, 1]; clamp the solver's round-off.
                            const double w = std::clamp(X(u, j), 0.0, 1.0);
                            if (w >= MIN_VORONOI_WEIGHT)
                              insert_top_k(frames_v, weights_v, first + j, w);
                          }
                        }
                      });
    progress.advance(static_cast<std::size_t>(count));
  }
  progress.finish();
  tbb::parallel_for(std::int64_t{0}, unknowns, [&](std::int64_t u) { normalize_weights(out, system.voxel_of(u)); });
  logger().debug("harmonic weights: {} frames, {} unknowns, factorisation {:.3f} s", frame_count, unknowns,
                 system.factor_seconds());
}

} // namespace framesim::shape_functions
