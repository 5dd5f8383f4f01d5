#pragma once
/// Material images built from segmented volume images (CT / MRI): a label image with a label → material table,
/// or images of Young's modulus (and optionally Poisson ratio and density). The material image is built on the
/// volume's own grid, voxel for voxel.
#include <cstdint>
#include <span>
#include <string_view>

#include "framesim/io/scalar_image.hpp"
#include "framesim/material/material.hpp"
#include "framesim/material/material_image.hpp"

namespace framesim::material {

/// One row of a label table: voxels whose label value is `label` get materials[material].
struct LabelMaterial {
  /// Marks a label as outside the object (air, background), like label 0.
  static constexpr int OUTSIDE = -1;

  std::int64_t label = 0; ///< the label value stored in the image
  int material = OUTSIDE; ///< index into the materials list, or OUTSIDE
};

/// Builds a material image from a label volume and a label → material table, on the volume's grid.
///
/// Label 0 is outside unless the table maps it; a table entry with material = LabelMaterial::OUTSIDE makes its
/// label outside too. Inside voxels get label = the material index and that material's E, ν, ρ; label_names are
/// the names of all `materials`, so label_names[label[v]] names the material of voxel v.
/// @param labels     label volume; every value must be an integer (any stored type is read as double)
/// @param table      label → material rows; each label at most once, material in [0, materials.size()) or OUTSIDE
/// @param materials  the materials the table refers to (E > 0 Pa, 0 <= ν < 0.5, ρ > 0 kg/m³ for those used)
/// @param where      names the input in messages (the file and the JSON pointer of the table)
/// @throws InputError naming `where` when a label value is not an integer (naming the voxel), labels present in
///         the image are missing from the table (naming all of them with their voxel counts), the table repeats a
///         label or refers to a missing material, a used material has invalid properties, or no voxel is inside.
[[nodiscard]] MaterialImage material_from_labels(const io::ScalarImage& labels, std::span<const LabelMaterial> table,
                                                 std::span<const Material> materials, std::string_view where);

/// Builds a material image from per-voxel property volumes, on the grid of `youngs_modulus`.
///
/// Voxels with E == 0 are outside; all others are inside with label 0 (label_names = {"volume"}): the
/// properties vary smoothly within one region rather than jumping between materials.
/// @param youngs_modulus  E, pascals; 0 (outside) or finite and > 0 (inside)
/// @param poisson_ratio   ν per voxel (in [0, 0.5) inside), or nullptr to use `default_poisson_ratio`
/// @param density         ρ per voxel, kg/m³ (> 0 inside), or nullptr to use `default_density`
/// @param where           names the input in messages (the files or the JSON pointer)
/// @throws InputError naming `where` when the images do not share one grid (naming the one that differs), a voxel
///         has a negative or non-finite E, or an inside voxel has ν outside [0, 0.5) or ρ not > 0 (naming the
///         voxel and value), a default is out of range, or no voxel is inside.
[[nodiscard]] MaterialImage material_from_fields(const io::ScalarImage& youngs_modulus,
                                                 const io::ScalarImage* poisson_ratio, const io::ScalarImage* density,
                                                 double default_poisson_ratio, double default_density,
                                                 std::string_view where);

} // namespace framesim::material
