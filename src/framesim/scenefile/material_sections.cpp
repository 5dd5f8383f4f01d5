// /materials and /shapes of a scene file.
#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/edit_distance.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

/// Range rules of the three material properties, shared by materials and shape overrides.
struct Property {
  const char* key;
  const char* rule;
  bool (*valid)(double);
};
constexpr Property YOUNGS_MODULUS{"E", "Young's modulus must be > 0 and at most 1e20 Pa",
                                  [](double v) { return material::valid_youngs_modulus(v); }};
constexpr Property POISSON_RATIO{"nu", "Poisson's ratio must be in [0, 0.5)",
                                 [](double v) { return v >= 0.0 && v < 0.5; }};
constexpr Property DENSITY{"rho", "density must be > 0 and at most 1e10 kg/m^3",
                           [](double v) { return material::valid_density(v); }};

double read_property(const JsonNode& node, const Property& property) {
  const double v = node.number();
  node.require(property.valid(v), property.rule);
  return v;
}

/// A shape override: a number (constant) or a graded field object.
material::ScalarField read_field(const JsonNode& node, const Property& property) {
  if (node.json().is_number())
    return material::ScalarField::constant(read_property(node, property));
  if (!node.is_object())
    node.fail_value("expected a number or a field object {\"axis\", \"start\", \"end\", \"start_value\", "
                    "\"end_value\", \"interpolation\"}");
  node.allow_keys({"axis", "start", "end", "start_value", "end_value", "interpolation"});
  const std::string axis_name = node.at("axis").choice({"x", "y", "z"});
  const int axis = axis_name[0] - 'x';
  const double start = node.at("start").number();
  const JsonNode end_node = node.at("end");
  const double end = end_node.number();
  end_node.require(end != start, fmt::format("field end must differ from start ({:g} m)", start));
  // The end values are validated per voxel by rasterize_shapes (only the values the voxels take matter);
  // here only what makes the field well defined.
  const JsonNode v0 = node.at("start_value");
  const JsonNode v1 = node.at("end_value");
  const double start_value = v0.number();
  const double end_value = v1.number();
  material::Interpolation interpolation = material::Interpolation::LINEAR;
  if (const auto i = node.find("interpolation"))
    material::parse_interpolation(i->choice({"linear", "log"}), interpolation);
  if (interpolation == material::Interpolation::LOG) {
    v0.require(start_value > 0.0, "log interpolation needs start_value > 0");
    v1.require(end_value > 0.0, "log interpolation needs end_value > 0");
  }
  return material::ScalarField::ramp(axis, start, end, start_value, end_value, interpolation);
}

material::Shape read_geometry(const JsonNode& node, const std::string& type) {
  if (type == "box") {
    material::Box box{node.at("min").vector3(), node.at("max").vector3()};
    const JsonNode max = node.at("max");
    max.require((box.max.array() > box.min.array()).all(),
                fmt::format("box max must exceed min = [{:g}, {:g}, {:g}] on every axis", box.min.x(), box.min.y(),
                            box.min.z()));
    return box;
  }
  if (type == "sphere") {
    const JsonNode radius = node.at("radius");
    material::Sphere sphere{node.at("centre").vector3(), radius.number()};
    radius.require(sphere.radius > 0.0, "sphere radius must be > 0 m");
    return sphere;
  }
  const JsonNode radius = node.at("radius");
  material::Cylinder cylinder{node.at("a").vector3(), node.at("b").vector3(), radius.number()};
  node.at("b").require(cylinder.a != cylinder.b, "cylinder end centres a and b must differ");
  radius.require(cylinder.radius > 0.0, "cylinder radius must be > 0 m");
  return cylinder;
}

} // namespace

std::vector<material::Material> read_materials(const JsonNode& node) {
  const auto items = node.elements();
  if (items.empty())
    node.fail("the materials list is empty; give at least one {\"name\", \"E\", \"nu\"}");
  std::vector<material::Material> materials;
  for (const auto& item : items) {
    item.allow_keys({"name", "E", "nu", "rho"});
    material::Material m;
    const JsonNode name = item.at("name");
    m.name = name.string();
    name.require(!m.name.empty(), "material name must not be empty");
    for (std::size_t j = 0; j < materials.size(); ++j)
      if (materials[j].name == m.name)
        name.fail_value(fmt::format("duplicate material name (also /materials/{}/name)", j));
    m.youngs_modulus = read_property(item.at("E"), YOUNGS_MODULUS);
    m.poisson_ratio = read_property(item.at("nu"), POISSON_RATIO);
    m.density = item.has("rho") ? read_property(item.at("rho"), DENSITY) : 1000.0;
    materials.push_back(std::move(m));
  }
  return materials;
}

std::vector<material::MaterialShape> read_shapes(const JsonNode& node, std::span<const material::Material> materials,
                                                 const std::filesystem::path& directory) {
  const auto items = node.elements();
  if (items.empty())
    node.fail("the shapes list is empty; give at least one shape (box, sphere, cylinder or mesh)");
  std::vector<std::string> names;
  for (const auto& m : materials)
    names.push_back(m.name);

  std::vector<material::MaterialShape> shapes;
  for (const auto& item : items) {
    if (!item.is_object())
      item.fail_value("expected an object {\"type\", geometry, \"material\"}");
    const std::string type = item.at("type").choice({"box", "sphere", "cylinder", "mesh"});
    if (type == "box")
      item.allow_keys({"type", "name", "material", "E", "nu", "rho", "min", "max"});
    else if (type == "sphere")
      item.allow_keys({"type", "name", "material", "E", "nu", "rho", "centre", "radius"});
    else if (type == "cylinder")
      item.allow_keys({"type", "name", "material", "E", "nu", "rho", "a", "b", "radius"});
    else
      item.allow_keys(
          {"type", "name", "material", "E", "nu", "rho", "file", "scale", "rotation", "translation", "method"});

    material::MaterialShape shape;
    shape.where = item.where();
    shape.name = item.string_or("name", "");
    for (const auto& other : shapes)
      if (!shape.name.empty() && other.name == shape.name)
        item.at("name").fail_value(fmt::format("duplicate shape name (also {})", other.where));
    if (type == "mesh") {
      material::MeshSolid solid;
      solid.file = item.at("file").string();
      if (const auto method = item.find("method")) {
        const std::string m = method->choice({"auto", "parity", "winding_number"});
        solid.method = m == "parity"           ? geometry::MeshVoxelizeMethod::PARITY
                       : m == "winding_number" ? geometry::MeshVoxelizeMethod::WINDING_NUMBER
                                               : geometry::MeshVoxelizeMethod::AUTO;
      }
      solid.mesh = read_placed_mesh(item, directory);
      shape.shape = std::move(solid);
    } else {
      shape.shape = read_geometry(item, type);
    }
    const JsonNode material = item.at("material");
    const std::string material_name = material.string();
    const auto it = std::find(names.begin(), names.end(), material_name);
    if (it == names.end()) {
      std::string list;
      for (const auto& n : names)
        list += (list.empty() ? "'" : ", '") + n + "'";
      material.fail_value(fmt::format("unknown material (materials: {}){}", list, did_you_mean(material_name, names)));
    }
    shape.material = static_cast<int>(it - names.begin());
    if (const auto e = item.find("E"))
      shape.youngs_modulus = read_field(*e, YOUNGS_MODULUS);
    if (const auto nu = item.find("nu"))
      shape.poisson_ratio = read_field(*nu, POISSON_RATIO);
    if (const auto rho = item.find("rho"))
      shape.density = read_field(*rho, DENSITY);
    shapes.push_back(std::move(shape));
  }
  return shapes;
}

} // namespace framesim::scenefile
