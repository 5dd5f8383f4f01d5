// Scenes (from files, documents or NumPy arrays), voxel grids, material images and the precomputation.
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "framesim/core/error.hpp"
#include "framesim/io/scalar_image.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/material/volume_material.hpp"
#include "framesim/pipeline/energy_placement.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "handles.hpp"

namespace framesim::python {

namespace {

/// `value` as one number when it is a Python number or a NumPy scalar (0-d array) of a numeric dtype.
std::optional<double> scalar_of(const py::handle& value) {
  if (py::isinstance<py::bool_>(value))
    return std::nullopt;
  if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value))
    return value.cast<double>();
  if (py::isinstance<py::array>(value) || py::hasattr(value, "dtype")) {
    const py::array a = py::array::ensure(value);
    if (a && a.ndim() == 0 && (a.dtype().kind() == 'f' || a.dtype().kind() == 'i' || a.dtype().kind() == 'u'))
      return DoubleArray::ensure(a).data()[0];
  }
  return std::nullopt;
}

/// The per-voxel values (x fastest) of an (nx, ny, nz) array indexed [i, j, k], or of a scalar; ValueError
/// naming `what` for another shape.
std::vector<double> voxel_values(const py::handle& value, const Eigen::Vector3i& dims, const std::string& what) {
  const auto n = static_cast<std::size_t>(dims.prod());
  if (const std::optional<double> v = scalar_of(value))
    return std::vector<double>(n, *v);
  const py::array raw = py::array::ensure(value);
  if (!raw || (raw.dtype().kind() != 'f' && raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u' &&
               raw.dtype().kind() != 'b'))
    throw py::value_error(fmt::format("{}: expected a number or a numeric array of shape ({}, {}, {})", what, dims.x(),
                                      dims.y(), dims.z()));
  // Fortran order: element [i, j, k] at i + nx (j + ny k), the grid's linear voxel index.
  using FortranArray = py::array_t<double, py::array::f_style | py::array::forcecast>;
  const FortranArray a = FortranArray::ensure(raw);
  if (a.ndim() != 3 || a.shape(0) != dims.x() || a.shape(1) != dims.y() || a.shape(2) != dims.z())
    throw py::value_error(fmt::format("{}: expected an array of shape ({}, {}, {}), got {}", what, dims.x(), dims.y(),
                                      dims.z(), shape_of(a)));
  return std::vector<double>(a.data(), a.data() + n);
}

Eigen::Vector3d vector3(const py::handle& value, const std::string& what, bool scalar_allowed) {
  if (const std::optional<double> v = scalar_of(value); scalar_allowed && v)
    return Eigen::Vector3d::Constant(*v);
  const std::vector<Eigen::Vector3d> p = points_from(value, what);
  if (p.size() != 1)
    throw py::value_error(fmt::format("{}: expected 3 numbers{}", what, scalar_allowed ? " or one" : ""));
  return p.front();
}

/// framesim.scene_from_arrays (the Python layer turns `sections` into JSON text).
std::shared_ptr<scenefile::Scene> scene_from_arrays(const py::handle& E, const py::handle& nu, const py::handle& rho,
                                                    const py::handle& inside, const py::handle& labels,
                                                    const std::vector<std::string>& label_names,
                                                    const py::handle& voxel_size, const py::handle& origin,
                                                    const std::string& sections, const std::string& file,
                                                    const std::filesystem::path& directory) {
  const py::array e_array = py::array::ensure(E);
  if (!e_array || e_array.ndim() != 3)
    throw py::value_error(
        fmt::format("E: expected a 3-D array of shape (nx, ny, nz), got {}",
                    e_array ? shape_of(e_array) : std::string(py::str(py::type::handle_of(E).attr("__name__")))));
  geometry::VoxelGrid grid;
  grid.dims = Eigen::Vector3i(static_cast<int>(e_array.shape(0)), static_cast<int>(e_array.shape(1)),
                              static_cast<int>(e_array.shape(2)));
  if (grid.dims.minCoeff() < 1)
    throw py::value_error(fmt::format("E: the grid has no voxels (shape {})", shape_of(e_array)));
  grid.spacing = vector3(voxel_size, "voxel_size", true);
  grid.origin = vector3(origin, "origin", false);
  if (!(grid.spacing.minCoeff() > 0.0))
    throw InputError(fmt::format("{}: voxel_size must be > 0 m, got [{:g}, {:g}, {:g}]", file, grid.spacing.x(),
                                 grid.spacing.y(), grid.spacing.z()));
  io::ScalarImage youngs{grid, voxel_values(E, grid.dims, "E")};
  if (!inside.is_none()) {
    const std::vector<double> mask = voxel_values(inside, grid.dims, "inside");
    for (std::size_t v = 0; v < mask.size(); ++v) {
      if (mask[v] == 0.0) {
        youngs.values[v] = 0.0; // outside: whatever E says there
      } else if (!(youngs.values[v] > 0.0)) {
        const Eigen::Vector3i ijk = grid.coords(static_cast<std::int64_t>(v));
        throw InputError(fmt::format("{}: E[{}, {}, {}] is {:g} Pa inside the mask; inside voxels need E > 0", file,
                                     ijk.x(), ijk.y(), ijk.z(), youngs.values[v]));
      }
    }
  }
  const std::optional<double> nu_value = scalar_of(nu);
  const std::optional<double> rho_value = scalar_of(rho);
  const bool nu_scalar = nu_value.has_value();
  const bool rho_scalar = rho_value.has_value();
  std::optional<io::ScalarImage> nu_image, rho_image;
  if (!nu_scalar)
    nu_image = io::ScalarImage{grid, voxel_values(nu, grid.dims, "nu")};
  if (!rho_scalar)
    rho_image = io::ScalarImage{grid, voxel_values(rho, grid.dims, "rho")};
  material::MaterialImage image =
      material::material_from_fields(youngs, nu_image ? &*nu_image : nullptr, rho_image ? &*rho_image : nullptr,
                                     nu_value.value_or(0.3), rho_value.value_or(1000.0), file);
  if (!labels.is_none()) {
    // Material regions: samples and weight fits do not straddle a label change (material/material_image.hpp).
    const std::vector<double> values = voxel_values(labels, grid.dims, "labels");
    int largest = -1;
    for (std::size_t v = 0; v < values.size(); ++v) {
      if (image.inside[v] == 0)
        continue;
      const double l = values[v];
      if (!(l >= 0.0 && l < 65536.0 && l == std::floor(l))) {
        const Eigen::Vector3i ijk = grid.coords(static_cast<std::int64_t>(v));
        throw py::value_error(
            fmt::format("labels[{}, {}, {}] = {:g}: inside voxels need an integer label in 0 .. 65535", ijk.x(),
                        ijk.y(), ijk.z(), l));
      }
      image.label[v] = static_cast<std::int32_t>(l);
      largest = std::max(largest, image.label[v]);
    }
    if (!label_names.empty() && static_cast<int>(label_names.size()) <= largest)
      throw py::value_error(fmt::format("label_names: {} names for labels up to {}", label_names.size(), largest));
    image.label_names = label_names;
    for (int l = static_cast<int>(image.label_names.size()); l <= largest; ++l)
      image.label_names.push_back(fmt::format("label_{}", l));
  } else if (!label_names.empty()) {
    throw py::value_error("label_names: given without labels");
  }
  auto material = std::make_shared<const material::MaterialImage>(std::move(image));
  nlohmann::json document = scenefile::parse_scene_text(sections, file);
  return std::make_shared<scenefile::Scene>(
      scenefile::parse_scene_with_material(std::move(document), std::move(material), file, directory));
}

py::object json_to_python(const nlohmann::json& value) {
  return py::module_::import("json").attr("loads")(value.dump());
}

} // namespace

void bind_scene(py::module_& m) {
  py::class_<geometry::VoxelGrid>(m, "VoxelGrid", "A regular grid of voxels (metres); linear index i + nx (j + ny k).")
      .def_property_readonly(
          "dims", [](const geometry::VoxelGrid& g) { return py::make_tuple(g.dims.x(), g.dims.y(), g.dims.z()); },
          "(nx, ny, nz)")
      .def_property_readonly(
          "spacing",
          [](const geometry::VoxelGrid& g) {
            return points_array({&g.spacing, 1}).attr("reshape")(3);
          },
          "voxel size per axis, metres")
      .def_property_readonly(
          "origin",
          [](const geometry::VoxelGrid& g) {
            return points_array({&g.origin, 1}).attr("reshape")(3);
          },
          "lower corner, metres")
      .def_property_readonly("voxel_count", &geometry::VoxelGrid::voxel_count)
      .def_property_readonly("voxel_volume", &geometry::VoxelGrid::voxel_volume, "m³")
      .def(
          "centres",
          [](const geometry::VoxelGrid& g) {
            std::vector<Eigen::Vector3d> c(static_cast<std::size_t>(g.voxel_count()));
            for (std::int64_t v = 0; v < g.voxel_count(); ++v)
              c[static_cast<std::size_t>(v)] = g.centre(v);
            return points_array(c);
          },
          "Voxel centres as a (voxel_count, 3) array in linear index order (x fastest).")
      .def("__repr__", [](const geometry::VoxelGrid& g) {
        return fmt::format("VoxelGrid(dims=({}, {}, {}), spacing=({:g}, {:g}, {:g}), origin=({:g}, {:g}, {:g}))",
                           g.dims.x(), g.dims.y(), g.dims.z(), g.spacing.x(), g.spacing.y(), g.spacing.z(),
                           g.origin.x(), g.origin.y(), g.origin.z());
      });

  py::class_<scenefile::Scene, std::shared_ptr<scenefile::Scene>>(m, "Scene",
                                                                  "A parsed, validated scene (docs/scene-format.md).")
      .def_property_readonly("name", [](const scenefile::Scene& s) { return s.name; })
      .def_property_readonly("file", [](const scenefile::Scene& s) { return s.file.string(); })
      .def_property_readonly("directory", [](const scenefile::Scene& s) { return s.directory.string(); })
      .def_property_readonly("grid", [](const scenefile::Scene& s) { return s.grid; })
      .def_property_readonly(
          "document", [](const scenefile::Scene& s) { return json_to_python(s.raw); },
          "The scene document as a dict (a copy; edit it and parse it again to change the scene).")
      .def_property_readonly(
          "model",
          [](const scenefile::Scene& s) { return std::string(scenefile::model_kind_name(s.simulation.model.kind)); })
      .def_property_readonly("frame_type",
                             [](const scenefile::Scene& s) {
                               return std::string(kinematics::frame_type_name(s.simulation.model.frame_type));
                             })
      .def_property_readonly("analysis",
                             [](const scenefile::Scene& s) {
                               const scenefile::AnalysisSpec& a = s.simulation.analysis;
                               return a.kind == scenefile::AnalysisSpec::Kind::STATIC ? "static" : "dynamic";
                             })
      .def_property_readonly("steps", [](const scenefile::Scene& s) { return s.simulation.analysis.steps; })
      .def_property_readonly("time_step", [](const scenefile::Scene& s) { return s.simulation.analysis.time_step; })
      .def("__repr__", [](const scenefile::Scene& s) {
        return fmt::format("<framesim.Scene '{}' ({}, {} analysis, {} steps)>", s.name,
                           scenefile::model_kind_name(s.simulation.model.kind),
                           s.simulation.analysis.kind == scenefile::AnalysisSpec::Kind::STATIC ? "static" : "dynamic",
                           s.simulation.analysis.steps);
      });

  m.def(
      "load_scene",
      [](const std::filesystem::path& path, const std::vector<std::string>& overrides) {
        py::gil_scoped_release release;
        return std::make_shared<scenefile::Scene>(scenefile::load_scene(path, overrides));
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{},
      "Reads a scene file; `overrides` are 'key.path=value' strings as for framesim run --set.");
  m.def(
      "_parse_scene_text",
      [](const std::string& text, const std::string& file, const std::filesystem::path& directory) {
        return std::make_shared<scenefile::Scene>(
            scenefile::parse_scene_document(scenefile::parse_scene_text(text, file), file, directory));
      },
      py::arg("text"), py::arg("file"), py::arg("directory"));
  m.def("_scene_from_arrays", &scene_from_arrays, py::arg("E"), py::arg("nu"), py::arg("rho"), py::arg("inside"),
        py::arg("labels"), py::arg("label_names"), py::arg("voxel_size"), py::arg("origin"), py::arg("sections"),
        py::arg("file"), py::arg("directory"));

  py::class_<material::MaterialImage, std::shared_ptr<material::MaterialImage>>(
      m, "MaterialImage", "Per-voxel material; arrays are read-only (nx, ny, nz) views indexed [i, j, k].")
      .def_property_readonly("grid", [](const material::MaterialImage& i) { return i.grid; })
      .def_property_readonly(
          "E",
          [](py::object self) {
            const auto& i = self.cast<const material::MaterialImage&>();
            return voxel_view(i.youngs_modulus, i.grid.dims, self);
          },
          "Young's modulus, Pa (0 outside)")
      .def_property_readonly(
          "nu",
          [](py::object self) {
            const auto& i = self.cast<const material::MaterialImage&>();
            return voxel_view(i.poisson_ratio, i.grid.dims, self);
          },
          "Poisson ratio (0 outside)")
      .def_property_readonly(
          "rho",
          [](py::object self) {
            const auto& i = self.cast<const material::MaterialImage&>();
            return voxel_view(i.density, i.grid.dims, self);
          },
          "density, kg/m³ (0 outside)")
      .def_property_readonly(
          "inside",
          [](py::object self) {
            const auto& i = self.cast<const material::MaterialImage&>();
            return voxel_view(i.inside, i.grid.dims, self).attr("view")("bool");
          },
          "inside mask (bool)")
      .def_property_readonly(
          "label",
          [](py::object self) {
            const auto& i = self.cast<const material::MaterialImage&>();
            return voxel_view(i.label, i.grid.dims, self);
          },
          "material label (index into label_names, -1 outside)")
      .def_property_readonly("label_names", [](const material::MaterialImage& i) { return i.label_names; })
      .def_property_readonly("inside_count", &material::MaterialImage::inside_count);

  py::class_<model::Precomputation, std::shared_ptr<model::Precomputation>>(
      m, "Precomputation", "Material image, frame placement and shape functions of a scene (framesim.precompute).")
      .def_property_readonly("material",
                             [](const std::shared_ptr<model::Precomputation>& p) {
                               // Aliasing: the image lives as long as the precomputation.
                               return std::shared_ptr<material::MaterialImage>(p, &p->material);
                             })
      .def_property_readonly("frame_count", [](const model::Precomputation& p) { return p.placement.frames.size(); })
      .def_property_readonly(
          "frame_positions",
          [](const model::Precomputation& p) {
            std::vector<Eigen::Vector3d> c;
            for (const placement::Frame& f : p.placement.frames)
              c.push_back(f.rest_position);
            return points_array(c);
          },
          "(n, 3) rest positions of the frames, metres (user frames first)")
      .def_property_readonly("frame_names",
                             [](const model::Precomputation& p) {
                               std::vector<std::string> names;
                               for (const placement::Frame& f : p.placement.frames)
                                 names.push_back(f.name);
                               return names;
                             })
      .def_property_readonly(
          "frame_motions",
          [](const model::Precomputation& p) {
            std::vector<std::string> motions;
            for (const placement::Frame& f : p.placement.frames)
              motions.emplace_back(placement::frame_motion_name(f.motion));
            return motions;
          },
          "How each frame may move: \"model\" (every DOF of the model's frame type), \"affine\" or \"rigid\" "
          "(frames.user[].type, frames.rigid_components)")
      .def_property_readonly("lloyd_iterations",
                             [](const model::Precomputation& p) { return p.placement.lloyd_iterations; })
      .def(
          "weights",
          [](const model::Precomputation& p) {
            const shape_functions::ShapeFunctions& sf = p.shape_functions;
            const std::int64_t voxels = sf.grid.voxel_count();
            Eigen::SparseMatrix<double, Eigen::RowMajor> W(voxels,
                                                           static_cast<Eigen::Index>(p.placement.frames.size()));
            std::vector<Eigen::Triplet<double>> entries;
            for (std::int64_t v = 0; v < voxels && sf.influences > 0; ++v)
              for (int s = 0; s < sf.count(v); ++s)
                entries.emplace_back(v, sf.frames[sf.slot(v, s)], sf.weights[sf.slot(v, s)]);
            W.setFromTriplets(entries.begin(), entries.end());
            return csr_array(W);
          },
          "Shape functions at the voxel centres: scipy.sparse.csr_array (voxel_count, frame_count), row v the "
          "weights of voxel v (linear index, x fastest; empty rows outside).")
      .def_property_readonly(
          "voronoi",
          [](py::object self) {
            const auto& p = self.cast<const model::Precomputation&>();
            if (p.voronoi.label.size() != static_cast<std::size_t>(p.material.grid.voxel_count()))
              return py::object(py::none()); // precompute(frames=False)
            return py::object(voxel_view(p.voronoi.label, p.material.grid.dims, self));
          },
          "(nx, ny, nz) Voronoi cell (frame index) of each voxel in the shape-function metric, -1 outside")
      .def_property_readonly("timings", [](const model::Precomputation& p) {
        py::dict d;
        for (const model::StageTiming& t : p.timings)
          d[py::str(t.stage)] = t.seconds;
        return d;
      });

  m.def(
      "precompute",
      [](const std::shared_ptr<scenefile::Scene>& s, bool frames) {
        py::gil_scoped_release release;
        // As framesim run and validate do: the scene's placement (error insertion, strain-energy density), and
        // the material image only for the FEM.
        return std::make_shared<model::Precomputation>(frames ? pipeline::precompute(*s)
                                                              : pipeline::precompute(*s, false));
      },
      py::arg("scene"), py::arg("frames") = true,
      "Material image, frame placement and shape functions of `scene`, as framesim run computes them (Lloyd "
      "relaxation in the scene's metric, or its frames.placement / frames.density; the material image only for an "
      "FEM scene); frames=False: the material image only.");
}

} // namespace framesim::python
