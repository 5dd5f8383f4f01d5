// The mesh as energy-stack inputs: Gauss samples, mass points, point influences and boundary face points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "framesim/core/error.hpp"
#include "framesim/fem/fem_discretization.hpp"

namespace framesim {
namespace {

using fem::HEX20_NODES;

// A grid of `dims` voxels (spacing h, origin o); voxel (i, j, k) is material when inside(i, j, k), with E, ν, ρ and
// label varying from voxel to voxel so that every sample's material can be traced back to its voxel.
material::MaterialImage image_of(const Eigen::Vector3i& dims, const std::function<bool(int, int, int)>& inside,
                                 const Eigen::Vector3d& h = Eigen::Vector3d(0.1, 0.2, 0.15),
                                 const Eigen::Vector3d& o = Eigen::Vector3d(-0.3, 0.5, 1.0)) {
  geometry::VoxelGrid grid;
  grid.dims = dims;
  grid.spacing = h;
  grid.origin = o;
  material::MaterialImage m = material::MaterialImage::empty(grid);
  m.label_names = {"soft", "hard"};
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3i c = grid.coords(v);
    if (!inside(c.x(), c.y(), c.z()))
      continue;
    const auto u = static_cast<std::size_t>(v);
    m.inside[u] = 1;
    m.youngs_modulus[u] = 1e5 * static_cast<double>(1 + v);
    m.poisson_ratio[u] = 0.2 + 0.01 * static_cast<double>(v % 10);
    m.density[u] = 1000.0 + 10.0 * static_cast<double>(v);
    m.label[u] = static_cast<std::int32_t>(v % 2);
  }
  return m;
}

material::MaterialImage l_shape() {
  return image_of({3, 3, 2}, [](int i, int j, int k) { return (i == 0 || j == 0) && !(i == 2 && k == 1); });
}

// Σ_a N_a x_a and Σ_a x_a ∇N_aᵀ for the influences of a point.
void expect_linear_precision(const fem::HexMesh& mesh, const std::vector<shape_functions::Influence>& influences,
                             const Eigen::Vector3d& position) {
  ASSERT_EQ(influences.size(), static_cast<std::size_t>(HEX20_NODES));
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d grad_x = Eigen::Matrix3d::Zero();
  double sum_n = 0.0;
  Eigen::Vector3d sum_grad = Eigen::Vector3d::Zero();
  for (const shape_functions::Influence& f : influences) {
    const Eigen::Vector3d& node = mesh.nodes[static_cast<std::size_t>(f.frame)];
    x += f.weight * node;
    grad_x += node * f.gradient.transpose();
    sum_n += f.weight;
    sum_grad += f.gradient;
    EXPECT_EQ(f.hessian, Eigen::Matrix3d::Zero());
  }
  // Coordinates O(1) m, gradients O(1/h) = O(10) 1/m: round-off well below 1e-11.
  EXPECT_LT((x - position).norm(), 1e-12);
  EXPECT_LT((grad_x - Eigen::Matrix3d::Identity()).norm(), 1e-11);
  EXPECT_NEAR(sum_n, 1.0, 1e-13);
  EXPECT_LT(sum_grad.norm(), 1e-11);
}

TEST(FemDiscretization, GaussSamples) {
  const material::MaterialImage m = l_shape();
  for (int s = 1; s <= 2; ++s)
    for (int n = 1; n <= 3; ++n) {
      SCOPED_TRACE(::testing::Message() << "s " << s << " n " << n);
      const fem::HexMesh mesh = fem::build_hex_mesh(m, s);
      const quadrature::Samples samples = fem::gauss_samples(mesh, m, n);
      const auto per_element = static_cast<std::size_t>(n * n * n);
      ASSERT_EQ(samples.size(), per_element * static_cast<std::size_t>(mesh.element_count()));
      EXPECT_EQ(samples.mode, quadrature::SampleMode::VOXEL);
      EXPECT_EQ(samples.region_count, static_cast<int>(samples.size()));
      const double inside_volume = static_cast<double>(m.inside_count()) * m.grid.voxel_volume();
      EXPECT_NEAR(samples.total_volume(), inside_volume, 1e-13 * inside_volume);
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const quadrature::Sample& sample = samples.samples[i];
        const auto e = static_cast<std::int32_t>(i / per_element);
        const std::int64_t v = mesh.element_voxel[static_cast<std::size_t>(e)];
        const auto u = static_cast<std::size_t>(v);
        EXPECT_EQ(sample.voxel, v);
        EXPECT_EQ(sample.voxel_count, 1);
        EXPECT_EQ(sample.youngs_modulus, m.youngs_modulus[u]);
        EXPECT_EQ(sample.poisson_ratio, m.poisson_ratio[u]);
        EXPECT_EQ(sample.density, m.density[u]);
        EXPECT_EQ(sample.label, m.label[u]);
        EXPECT_EQ(sample.moments.second, Eigen::Matrix3d::Zero());
        EXPECT_EQ(sample.youngs_modulus_moments.first, Eigen::Vector3d::Zero());
        EXPECT_EQ(sample.fit_order, 0);
        EXPECT_EQ(sample.rigid_frame, -1);
        EXPECT_GT(sample.volume, 0.0);
        // Inside the element's box.
        const Eigen::Vector3d lo = mesh.element_origin[static_cast<std::size_t>(e)];
        EXPECT_TRUE(((sample.position - lo).array() > 0.0).all() &&
                    ((sample.position - lo - mesh.element_size).array() < 0.0).all());
        expect_linear_precision(mesh, sample.influences, sample.position);
      }
      for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
        const std::int32_t first = samples.voxel_sample[static_cast<std::size_t>(v)];
        if (!m.inside[static_cast<std::size_t>(v)]) {
          EXPECT_EQ(first, -1);
          continue;
        }
        ASSERT_GE(first, 0);
        EXPECT_EQ(samples.samples[static_cast<std::size_t>(first)].voxel, v);
        if (first > 0) {
          EXPECT_NE(samples.samples[static_cast<std::size_t>(first - 1)].voxel, v) << "not the first of voxel " << v;
        }
      }
    }
}

TEST(FemDiscretization, MassPointsIntegrateTheMass) {
  const material::MaterialImage m = l_shape();
  double total_mass = 0.0;
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v)
    total_mass += m.density[static_cast<std::size_t>(v)] * m.grid.voxel_volume();
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 2);
  const energy::MassPoints points = fem::fem_mass_points(mesh, m, 3);
  const quadrature::Samples samples = fem::gauss_samples(mesh, m, 3);
  ASSERT_EQ(points.size(), samples.size());
  EXPECT_NEAR(points.total_mass(), total_mass, 1e-13 * total_mass);
  EXPECT_TRUE(std::is_sorted(points.voxels.begin(), points.voxels.end()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(points.points[i].rest_position, samples.samples[i].position);
    EXPECT_EQ(points.volumes[i], samples.samples[i].volume);
    EXPECT_DOUBLE_EQ(points.masses[i], samples.samples[i].density * samples.samples[i].volume);
    EXPECT_EQ(points.voxels[i], samples.samples[i].voxel);
    expect_linear_precision(mesh, points.points[i].influences, points.points[i].rest_position);
  }
}

// The consistent mass matrix M_ab = Σ_g m_g N_a N_b of one element.
Eigen::MatrixXd element_mass_matrix(const fem::HexMesh& mesh, const energy::MassPoints& points) {
  Eigen::MatrixXd mass = Eigen::MatrixXd::Zero(mesh.node_count(), mesh.node_count());
  for (std::size_t i = 0; i < points.size(); ++i)
    for (const shape_functions::Influence& a : points.points[i].influences)
      for (const shape_functions::Influence& b : points.points[i].influences)
        mass(a.frame, b.frame) += points.masses[i] * a.weight * b.weight;
  return mass;
}

TEST(FemDiscretization, ConsistentMassIsExactFromThreeGaussPoints) {
  const material::MaterialImage m = image_of({1, 1, 1}, [](int, int, int) { return true; });
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 1);
  const Eigen::MatrixXd m3 = element_mass_matrix(mesh, fem::fem_mass_points(mesh, m, 3));
  const Eigen::MatrixXd m4 = element_mass_matrix(mesh, fem::fem_mass_points(mesh, m, 4));
  const Eigen::MatrixXd m2 = element_mass_matrix(mesh, fem::fem_mass_points(mesh, m, 2));
  EXPECT_LT((m3 - m4).norm(), 1e-13 * m4.norm());
  EXPECT_GT((m2 - m4).norm(), 1e-3 * m4.norm()) << "N_a N_b has degree 4 per variable: 2 points are not enough";
  EXPECT_NEAR(m4.sum(), m.density[0] * m.grid.voxel_volume(), 1e-12);
}

TEST(FemDiscretization, PointInfluencesAtLocatedPoints) {
  const std::uint64_t seed = 3;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const material::MaterialImage m = l_shape();
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 2);
  int found = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d p =
        m.grid.origin + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(m.grid.upper() - m.grid.origin);
    const auto point = fem::locate(mesh, p);
    const auto v = m.grid.find_voxel(p);
    if (!v || !m.inside[static_cast<std::size_t>(*v)])
      continue;
    ASSERT_TRUE(point.has_value());
    ++found;
    expect_linear_precision(mesh, fem::fem_point_influences(mesh, *point), p);
  }
  EXPECT_GT(found, 20);
}

// Nodal forces f_a = Σ_g area_g N_a(p_g) of a unit traction.
Eigen::VectorXd unit_traction_loads(const fem::HexMesh& mesh, const fem::FacePoints& faces) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(mesh.node_count());
  for (std::size_t g = 0; g < faces.points.size(); ++g)
    for (const shape_functions::Influence& a : faces.points[g].influences)
      f[a.frame] += faces.areas[g] * a.weight;
  return f;
}

TEST(FemDiscretization, FaceLoadsAreConsistent) {
  const material::MaterialImage m = image_of({1, 1, 1}, [](int, int, int) { return true; });
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 1);
  const Eigen::AlignedBox3d everywhere(m.grid.origin - Eigen::Vector3d::Ones(),
                                       m.grid.upper() + Eigen::Vector3d::Ones());
  const double area = m.grid.spacing.x() * m.grid.spacing.y();
  for (int n = 2; n <= 4; ++n) {
    const fem::FacePoints top = fem::boundary_face_points(mesh, m, 2, 1, everywhere, n);
    ASSERT_EQ(top.points.size(), static_cast<std::size_t>(n * n));
    const Eigen::VectorXd f = unit_traction_loads(mesh, top);
    EXPECT_NEAR(f.sum(), area, 1e-15);
    const auto& element = mesh.elements[0];
    // Top face ζ = +1: corners 4–7, mid-edge nodes 12–15; nothing on the others.
    for (int a = 0; a < HEX20_NODES; ++a) {
      const double expected = a >= 4 && a <= 7 ? -area / 12.0 : (a >= 12 && a <= 15 ? area / 3.0 : 0.0);
      EXPECT_NEAR(f[element[static_cast<std::size_t>(a)]], expected, 1e-15) << "n " << n << " node " << a;
    }
    for (const kinematics::PointInfluences& p : top.points)
      EXPECT_NEAR(p.rest_position.z(), m.grid.upper().z(), 1e-12);
  }
}

TEST(FemDiscretization, FacePointsCoverTheBoundaryFacesInTheBox) {
  // Two voxels along x, each split in 2: the +x boundary has one voxel face (the shared face is interior),
  // the -z boundary two.
  const material::MaterialImage m = image_of({3, 1, 1}, [](int i, int, int) { return i < 2; });
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 2);
  const Eigen::Vector3d h = m.grid.spacing;
  const Eigen::AlignedBox3d everywhere(m.grid.origin - Eigen::Vector3d::Ones(),
                                       m.grid.upper() + Eigen::Vector3d::Ones());
  const auto total = [](const fem::FacePoints& faces) {
    double a = 0.0;
    for (double ai : faces.areas)
      a += ai;
    return a;
  };
  const fem::FacePoints plus_x = fem::boundary_face_points(mesh, m, 0, 1, everywhere, 2);
  EXPECT_EQ(plus_x.points.size(), 4u * 4u); // 2×2 element faces, 2×2 Gauss points each
  EXPECT_NEAR(total(plus_x), h.y() * h.z(), 1e-15);
  for (const kinematics::PointInfluences& p : plus_x.points)
    EXPECT_NEAR(p.rest_position.x(), m.grid.origin.x() + 2.0 * h.x(), 1e-12);
  EXPECT_NEAR(total(fem::boundary_face_points(mesh, m, 2, -1, everywhere, 3)), 2.0 * h.x() * h.y(), 1e-15);
  const Eigen::VectorXd f = unit_traction_loads(mesh, fem::boundary_face_points(mesh, m, 2, -1, everywhere, 3));
  EXPECT_NEAR(f.sum(), 2.0 * h.x() * h.y(), 1e-15);
  // A box holding only the first voxel's -z face centre.
  const Eigen::Vector3d c = m.grid.centre(std::int64_t{0}) - Eigen::Vector3d(0.0, 0.0, 0.5 * h.z());
  const Eigen::AlignedBox3d first(c - 0.1 * h, c + 0.1 * h);
  EXPECT_NEAR(total(fem::boundary_face_points(mesh, m, 2, -1, first, 2)), h.x() * h.y(), 1e-15);
  // A box around the interior face between the two voxels: no boundary face there.
  const Eigen::Vector3d shared = m.grid.origin + Eigen::Vector3d(h.x(), 0.5 * h.y(), 0.5 * h.z());
  EXPECT_TRUE(fem::boundary_face_points(mesh, m, 0, 1, Eigen::AlignedBox3d(shared - 0.1 * h, shared + 0.1 * h), 2)
                  .points.empty());
}

TEST(FemDiscretization, RejectsBadGaussPointCounts) {
  const material::MaterialImage m = image_of({1, 1, 1}, [](int, int, int) { return true; });
  const fem::HexMesh mesh = fem::build_hex_mesh(m, 1);
  const Eigen::AlignedBox3d box(m.grid.origin, m.grid.upper());
  for (int n : {0, 5}) {
    EXPECT_THROW((void)fem::gauss_samples(mesh, m, n), InputError) << n;
    EXPECT_THROW((void)fem::fem_mass_points(mesh, m, n), InputError) << n;
    EXPECT_THROW((void)fem::boundary_face_points(mesh, m, 0, 1, box, n), InputError) << n;
  }
}

} // namespace
} // namespace framesim
