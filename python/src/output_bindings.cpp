// What a simulated state gives back: positions and deformation gradients of material points (PointMap), stresses,
// samples, embedded meshes, the files `framesim run` writes (ResultWriter) and comparisons of two models.
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/stress_measures.hpp"
#include "framesim/core/error.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/output/embedded_mesh.hpp"
#include "framesim/output/result_writer.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "handles.hpp"

namespace framesim::python {

namespace {

/// framesim.PointMap: material points carried by a simulation's frames (or FEM nodes), with the law of the
/// material at each point for stresses.
struct PointMap {
  std::shared_ptr<SimulationHandle> owner;
  std::vector<kinematics::PointInfluences> points;
  kinematics::SkinningMap map;
  std::vector<constitutive::ConstitutiveLaw> laws;
};

/// The material voxel a rest point belongs to: the inside voxel containing it, else the inside voxel among its
/// 26 neighbours with the nearest centre (points up to one voxel outside, as Simulation::point_influences).
std::int64_t material_voxel(const material::MaterialImage& material, const Eigen::Vector3d& p) {
  const geometry::VoxelGrid& grid = material.grid;
  const Eigen::Vector3i ijk = grid.voxel_of(p);
  std::int64_t best = -1;
  double best_distance = 0.0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i n = ijk + Eigen::Vector3i(dx, dy, dz);
        if (!grid.contains(n))
          continue;
        const std::int64_t v = grid.index(n);
        if (material.inside[static_cast<std::size_t>(v)] == 0)
          continue;
        const double d = (dx == 0 && dy == 0 && dz == 0) ? -1.0 : (grid.centre(v) - p).squaredNorm();
        if (best < 0 || d < best_distance) {
          best = v;
          best_distance = d;
        }
      }
  return best;
}

} // namespace

/// The integration samples as material points (their volume-averaged E and ν), as the result writer's samples.
struct SampleMap {
  kinematics::SkinningMap map;
  std::vector<constitutive::ConstitutiveLaw> laws;

  explicit SampleMap(const simulation::Simulation& s) {
    std::vector<kinematics::PointInfluences> points;
    for (const quadrature::Sample& sample : s.model().samples().samples) {
      points.push_back({sample.position, sample.influences});
      laws.push_back(constitutive::ConstitutiveLaw::from_youngs_modulus(s.spec().elasticity.law, sample.youngs_modulus,
                                                                        sample.poisson_ratio));
    }
    map = s.skinning_map(points, kinematics::MapOrder::DEFORMATION_GRADIENT);
  }
};

namespace {

/// framesim.EmbeddedMesh: the C++ EmbeddedMesh with the simulation whose DOFs it reads.
struct MeshHandle {
  std::shared_ptr<SimulationHandle> owner;
  std::shared_ptr<output::EmbeddedMesh> mesh;
};

std::shared_ptr<PointMap> make_point_map(const std::shared_ptr<SimulationHandle>& h,
                                         const std::vector<Eigen::Vector3d>& rest, const std::string& what) {
  auto pm = std::make_shared<PointMap>();
  pm->owner = h;
  const simulation::Simulation& s = **h;
  pm->points.resize(rest.size());
  {
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < rest.size(); ++i)
      pm->points[i] = s.model().point_influences(rest[i], fmt::format("{}[{}]", what, i));
  }
  pm->map = s.skinning_map(pm->points, kinematics::MapOrder::DEFORMATION_GRADIENT);
  const material::MaterialImage& material = h->pre->material;
  for (const Eigen::Vector3d& p : rest) {
    const std::int64_t v = material_voxel(material, p);
    const auto u = static_cast<std::size_t>(std::max<std::int64_t>(v, 0));
    pm->laws.push_back(constitutive::ConstitutiveLaw::from_youngs_modulus(
        s.spec().elasticity.law, v >= 0 ? material.youngs_modulus[u] : 0.0, v >= 0 ? material.poisson_ratio[u] : 0.0));
  }
  return pm;
}

Eigen::VectorXd state_or(const SimulationHandle& h, const py::handle& q) {
  if (q.is_none())
    return h->q();
  const auto d = kinematics::dof_count(h->model().frame_type());
  return matrix_from(q, h->dof_count() / d, d, "q");
}

py::array_t<double> cauchy_stresses(std::span<const Eigen::Matrix3d> F,
                                    std::span<const constitutive::ConstitutiveLaw> laws) {
  std::vector<Eigen::Matrix3d> sigma(F.size());
  for (std::size_t i = 0; i < F.size(); ++i)
    sigma[i] = constitutive::cauchy_stress(laws[i].first_piola(F[i]), F[i]);
  return matrices_array(sigma);
}

py::array_t<double> von_mises_of(std::span<const Eigen::Matrix3d> F,
                                 std::span<const constitutive::ConstitutiveLaw> laws) {
  const std::vector<double> s = constitutive::von_mises_stresses(F, laws);
  return py::array_t<double>(static_cast<py::ssize_t>(s.size()), s.data());
}

py::object weights_of(const std::vector<kinematics::PointInfluences>& points, Eigen::Index frames) {
  Eigen::SparseMatrix<double, Eigen::RowMajor> W(static_cast<Eigen::Index>(points.size()), frames);
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t i = 0; i < points.size(); ++i)
    for (const shape_functions::Influence& inf : points[i].influences)
      if (inf.frame >= 0)
        entries.emplace_back(static_cast<int>(i), inf.frame, inf.weight);
  W.setFromTriplets(entries.begin(), entries.end());
  return csr_array(W);
}

py::dict comparison_dict(const validation::ModelComparison& c, const geometry::VoxelGrid& grid) {
  py::dict d;
  d["l2_error"] = c.l2_error;
  d["max_error"] = c.max_error;
  d["max_reference"] = c.max_reference;
  d["energy_model"] = c.energy_model;
  d["energy_reference"] = c.energy_reference;
  d["energy_error"] = c.energy_error();
  py::list probes;
  for (const validation::ProbeComparison& p : c.probes) {
    py::dict e;
    e["name"] = p.name;
    e["model"] = points_array({&p.model, 1}).attr("reshape")(3);
    e["reference"] = points_array({&p.reference, 1}).attr("reshape")(3);
    e["relative_error"] = p.relative_error();
    probes.append(e);
  }
  d["probes"] = probes;
  // (nx, ny, nz) indexed [i, j, k], NaN outside.
  py::array_t<double> err({static_cast<py::ssize_t>(grid.dims.x()), static_cast<py::ssize_t>(grid.dims.y()),
                           static_cast<py::ssize_t>(grid.dims.z())},
                          {static_cast<py::ssize_t>(sizeof(double)),
                           static_cast<py::ssize_t>(sizeof(double)) * grid.dims.x(),
                           static_cast<py::ssize_t>(sizeof(double)) * grid.dims.x() * grid.dims.y()});
  std::copy(c.voxel_error.begin(), c.voxel_error.end(), err.mutable_data());
  d["voxel_error"] = err;
  return d;
}

} // namespace

void bind_outputs(py::module_& m) {
  py::class_<PointMap, std::shared_ptr<PointMap>>(
      m, "PointMap",
      "Material points at fixed rest positions carried by a simulation's frames: positions, deformation "
      "gradients, stresses, weights and the Jacobian (the C++ kinematics::LinearMap).")
      .def_property_readonly("point_count", [](const PointMap& p) { return p.points.size(); })
      .def_property_readonly("rest_positions",
                             [](const PointMap& p) {
                               std::vector<Eigen::Vector3d> r;
                               for (const auto& pt : p.points)
                                 r.push_back(pt.rest_position);
                               return points_array(r);
                             })
      .def(
          "positions",
          [](const PointMap& p, const py::handle& q) { return points_array(p.map.points(state_or(*p.owner, q))); },
          py::arg("q") = py::none(), "(m, 3) positions for DOFs q (the simulation's current state when None).")
      .def(
          "displacements",
          [](const PointMap& p, const py::handle& q) {
            std::vector<Eigen::Vector3d> x = p.map.points(state_or(*p.owner, q));
            for (std::size_t i = 0; i < x.size(); ++i)
              x[i] -= p.points[i].rest_position;
            return points_array(x);
          },
          py::arg("q") = py::none(), "(m, 3) positions minus rest positions.")
      .def(
          "deformation_gradients",
          [](const PointMap& p, const py::handle& q) {
            return matrices_array(p.map.deformation_gradients(state_or(*p.owner, q)));
          },
          py::arg("q") = py::none(), "(m, 3, 3) F = ∂x/∂p.")
      .def(
          "stresses",
          [](const PointMap& p, const py::handle& q) {
            return cauchy_stresses(p.map.deformation_gradients(state_or(*p.owner, q)), p.laws);
          },
          py::arg("q") = py::none(), "(m, 3, 3) Cauchy stress, Pa, with the law and material at each point.")
      .def(
          "von_mises",
          [](const PointMap& p, const py::handle& q) {
            return von_mises_of(p.map.deformation_gradients(state_or(*p.owner, q)), p.laws);
          },
          py::arg("q") = py::none(), "(m,) von Mises stress, Pa.")
      .def(
          "weights", [](const PointMap& p) { return weights_of(p.points, p.map.linear().frame_count()); },
          "scipy.sparse.csr_array (m, frames): the shape functions at each point.")
      .def(
          "jacobian", [](const PointMap& p) { return csr_array(p.map.linear().point_matrix()); },
          "scipy.sparse.csr_array (3m, dof_count): positions.ravel() = J @ q.ravel() (x is linear in q). With "
          "/model/blending \"dual_quaternion\" it is linear blending's, which DQS agrees with to first order "
          "at rest.");

  py::class_<MeshHandle, std::shared_ptr<MeshHandle>>(
      m, "EmbeddedMesh", "A triangle mesh carried by the frames (its rest vertices' influences evaluated once).")
      .def_property_readonly("name", [](const MeshHandle& e) { return e.mesh->name(); })
      .def_property_readonly("rest_vertices", [](const MeshHandle& e) { return points_array(e.mesh->rest().vertices); })
      .def_property_readonly(
          "triangles",
          [](const MeshHandle& e) {
            const auto& t = e.mesh->rest().triangles;
            py::array_t<std::int64_t> a(std::vector<py::ssize_t>{static_cast<py::ssize_t>(t.size()), 3});
            for (std::size_t i = 0; i < t.size(); ++i)
              for (std::size_t c = 0; c < 3; ++c)
                a.mutable_data()[3 * i + c] = t[i][c];
            return a;
          })
      .def_property_readonly("outside_vertices", [](const MeshHandle& e) { return e.mesh->outside_vertices(); })
      .def(
          "positions",
          [](const MeshHandle& e, const py::handle& q) {
            return points_array(e.mesh->positions(state_or(*e.owner, q)));
          },
          py::arg("q") = py::none(), "(vertices, 3) deformed positions for DOFs q (the current state when None).");

  py::class_<output::ResultWriter, std::shared_ptr<output::ResultWriter>>(
      m, "ResultWriter",
      "The files `framesim run` writes (ParaView series of surface, frames, samples, meshes; probes.csv) for a "
      "simulation's current state at each write().")
      .def(py::init([](const std::shared_ptr<SimulationHandle>& h, const std::filesystem::path& directory) {
             // The writer keeps a reference to the simulation: the Python object keeps the handle alive.
             return std::make_shared<output::ResultWriter>(**h, directory);
           }),
           py::arg("simulation"), py::arg("directory"), py::keep_alive<1, 2>())
      .def("write", &output::ResultWriter::write, py::call_guard<py::gil_scoped_release>())
      .def("write_picture", &output::ResultWriter::write_picture, py::arg("file"))
      .def("probe_displacements", [](const output::ResultWriter& w) { return points_array(w.probe_displacements()); });

  m.def(
      "_point_map",
      [](const std::shared_ptr<SimulationHandle>& h, const py::handle& points) {
        return make_point_map(h, points_from(points, "points"), "points");
      },
      py::arg("simulation"), py::arg("points"));
  m.def(
      "_samples",
      [](const std::shared_ptr<SimulationHandle>& h) {
        const quadrature::Samples& samples = (*h)->model().samples();
        std::vector<Eigen::Vector3d> positions;
        std::vector<double> volumes, E, nu, rho;
        std::vector<std::int64_t> voxels;
        for (const quadrature::Sample& s : samples.samples) {
          positions.push_back(s.position);
          volumes.push_back(s.volume);
          E.push_back(s.youngs_modulus);
          nu.push_back(s.poisson_ratio);
          rho.push_back(s.density);
          voxels.push_back(s.voxel_count);
        }
        const auto n = static_cast<py::ssize_t>(positions.size());
        py::dict d;
        d["positions"] = points_array(positions);
        d["volumes"] = py::array_t<double>(n, volumes.data());
        d["E"] = py::array_t<double>(n, E.data());
        d["nu"] = py::array_t<double>(n, nu.data());
        d["rho"] = py::array_t<double>(n, rho.data());
        d["voxel_counts"] = py::array_t<std::int64_t>(n, voxels.data());
        return d;
      },
      py::arg("simulation"));
  m.def(
      "_sample_stresses",
      [](const std::shared_ptr<SimulationHandle>& h, const py::handle& q) {
        if (!h->sample_map)
          h->sample_map = std::make_shared<const SampleMap>(**h);
        const std::vector<Eigen::Matrix3d> F = h->sample_map->map.deformation_gradients(state_or(*h, q));
        return py::make_tuple(cauchy_stresses(F, h->sample_map->laws), von_mises_of(F, h->sample_map->laws));
      },
      py::arg("simulation"), py::arg("q"));
  m.def(
      "_embed_mesh",
      [](const std::shared_ptr<SimulationHandle>& h, const py::handle& vertices, const py::handle& triangles,
         const std::string& name) {
        geometry::TriangleMesh mesh;
        mesh.vertices = points_from(vertices, "vertices");
        const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> t =
            py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
        if (!t || t.ndim() != 2 || t.shape(1) != 3)
          throw py::value_error(fmt::format("triangles: expected an integer array of shape (t, 3), got {}",
                                            t ? shape_of(t) : std::string("a non-array")));
        for (py::ssize_t i = 0; i < t.shape(0); ++i) {
          std::array<std::int32_t, 3> tri{};
          for (int c = 0; c < 3; ++c) {
            const std::int64_t v = t.at(i, c);
            if (v < 0 || v >= static_cast<std::int64_t>(mesh.vertices.size()))
              throw py::value_error(fmt::format("triangles[{}, {}] = {}: not a vertex index (0 .. {})", i, c, v,
                                                mesh.vertices.size() - 1));
            tri[static_cast<std::size_t>(c)] = static_cast<std::int32_t>(v);
          }
          mesh.triangles.push_back(tri);
        }
        py::gil_scoped_release release;
        return std::make_shared<MeshHandle>(
            MeshHandle{h, std::make_shared<output::EmbeddedMesh>(**h, std::move(mesh), name, name)});
      },
      py::arg("simulation"), py::arg("vertices"), py::arg("triangles"), py::arg("name"));
  m.def(
      "_output_meshes",
      [](const std::shared_ptr<SimulationHandle>& h) {
        std::vector<std::shared_ptr<MeshHandle>> out;
        for (const scenefile::OutputMeshSpec& spec : (*h)->spec().output.meshes)
          out.push_back(std::make_shared<MeshHandle>(
              MeshHandle{h, std::make_shared<output::EmbeddedMesh>(**h, *spec.mesh, spec.name, spec.where)}));
        return out;
      },
      py::arg("simulation"));
  m.def(
      "_displacements_at",
      [](const std::shared_ptr<SimulationHandle>& h, const py::handle& points, const py::handle& q) {
        const std::vector<Eigen::Vector3d> rest = points_from(points, "points");
        return points_array(
            (*h)->displacements_at(state_or(*h, q), rest, [](std::size_t i) { return fmt::format("points[{}]", i); }));
      },
      py::arg("simulation"), py::arg("points"), py::arg("q") = py::none());
  m.def(
      "_voxel_displacements",
      [](const std::shared_ptr<SimulationHandle>& h) {
        const validation::VoxelDisplacements u = validation::voxel_displacements(**h);
        const auto n = static_cast<py::ssize_t>(u.voxels.size());
        return py::make_tuple(py::array_t<std::int64_t>(n, u.voxels.data()), points_array(u.u),
                              py::array_t<double>(n, u.volumes.data()));
      },
      py::arg("simulation"));
  m.def(
      "compare_models",
      [](const std::shared_ptr<SimulationHandle>& model, const std::shared_ptr<SimulationHandle>& reference) {
        const bool same = model->pre->material.grid.dims == reference->pre->material.grid.dims &&
                          model->pre->material.grid.spacing == reference->pre->material.grid.spacing &&
                          model->pre->material.grid.origin == reference->pre->material.grid.origin;
        const validation::ModelComparison c = same ? validation::compare_models(**model, **reference)
                                                   : validation::compare_models_across_grids(**model, **reference);
        return comparison_dict(c, reference->pre->material.grid);
      },
      py::arg("model"), py::arg("reference"),
      "Errors of `model`'s current state against `reference`'s (the numbers framesim validate reports): "
      "l2_error, max_error, energy_error, probes, voxel_error ((nx, ny, nz) on the reference grid).");
}

} // namespace framesim::python
