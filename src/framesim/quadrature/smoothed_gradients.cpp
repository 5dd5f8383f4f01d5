#include "framesim/quadrature/smoothed_gradients.hpp"

#include <algorithm>
#include <vector>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

namespace {

/// The voxels of each sample, CSR: voxels[offsets[s] .. offsets[s + 1]) in increasing order.
struct SampleVoxels {
  std::vector<std::size_t> offsets;
  std::vector<std::int64_t> voxels;
};

SampleVoxels sample_voxels(const Samples& samples) {
  SampleVoxels out;
  out.offsets.assign(samples.size() + 1, 0);
  for (const std::int32_t s : samples.voxel_sample)
    if (s >= 0)
      ++out.offsets[static_cast<std::size_t>(s) + 1];
  for (std::size_t s = 0; s < samples.size(); ++s)
    out.offsets[s + 1] += out.offsets[s];
  out.voxels.resize(out.offsets.back());
  std::vector<std::size_t> next(out.offsets.begin(), out.offsets.end() - 1);
  for (std::size_t v = 0; v < samples.voxel_sample.size(); ++v)
    if (const std::int32_t s = samples.voxel_sample[v]; s >= 0)
      out.voxels[next[static_cast<std::size_t>(s)]++] = static_cast<std::int64_t>(v);
  return out;
}

double slowness(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf, std::int64_t v) {
  return sf.rigid_owner_of(v) >= 0 ? 0.0 : 1.0 / material.youngs_modulus[static_cast<std::size_t>(v)];
}

/// Σ_f w_i(f) n_f A_f of one sample, per frame.
struct FaceSums {
  std::vector<std::int32_t> frames;
  std::vector<Eigen::Vector3d> sums;

  void add(std::int32_t frame, const Eigen::Vector3d& value) {
    for (std::size_t i = 0; i < frames.size(); ++i)
      if (frames[i] == frame) {
        sums[i] += value;
        return;
      }
    frames.push_back(frame);
    sums.push_back(value);
  }
};

} // namespace

std::pair<double, double> face_coefficients(const material::MaterialImage& material,
                                            const shape_functions::ShapeFunctions& sf, std::int64_t a, std::int64_t b) {
  const double sa = slowness(material, sf, a);
  const double sb = slowness(material, sf, b);
  if (!(sa + sb > 0.0))
    return {0.5, 0.5};
  // α_a = s_b/(s_a + s_b) computed as 1 − α_b would not be symmetric in the last bit; both sides evaluate the
  // same two quotients in swapped roles, so the face value is the same number from either side.
  return {sb / (sa + sb), sa / (sa + sb)};
}

void smooth_gradients(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                      bool boundary_extrapolation, Samples& samples) {
  const geometry::VoxelGrid& grid = material.grid;
  FRAMESIM_CHECK(grid.dims == sf.grid.dims && grid.spacing == sf.grid.spacing,
                 "smooth_gradients: the material image and the shape functions are on different grids");
  FRAMESIM_CHECK(samples.voxel_sample.size() == static_cast<std::size_t>(grid.voxel_count()),
                 "smooth_gradients: {} voxel_sample entries for {} voxels", samples.voxel_sample.size(),
                 grid.voxel_count());
  const SampleVoxels lists = sample_voxels(samples);
  const Eigen::Vector3d h = grid.spacing;
  const Eigen::Vector3d area(h.y() * h.z(), h.x() * h.z(), h.x() * h.y());

  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, samples.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
        FaceSums faces;
        for (std::size_t s = r.begin(); s != r.end(); ++s) {
          faces.frames.clear();
          faces.sums.clear();
          Sample& sample = samples.samples[s];
          // A sample inside one rigid region: every face carries w = 1 for its frame, and 1·Σ n_f A_f = 0 over the
          // closed surface, which the sum would only give up to round-off (A_f need not be a power of two).
          const std::int32_t owner = sf.rigid_owner_of(lists.voxels[lists.offsets[s]]);
          if (owner >= 0 && std::all_of(lists.voxels.begin() + static_cast<std::ptrdiff_t>(lists.offsets[s]),
                                        lists.voxels.begin() + static_cast<std::ptrdiff_t>(lists.offsets[s + 1]),
                                        [&](std::int64_t v) { return sf.rigid_owner_of(v) == owner; })) {
            for (shape_functions::Influence& f : sample.influences)
              f.gradient.setZero();
            continue;
          }
          for (std::size_t k = lists.offsets[s]; k < lists.offsets[s + 1]; ++k) {
            const std::int64_t a = lists.voxels[k];
            const Eigen::Vector3i ijk = grid.coords(a);
            const int count_a = sf.count(a);
            for (int axis = 0; axis < 3; ++axis)
              for (const int side : {-1, 1}) {
                Eigen::Vector3i u = ijk;
                u[axis] += side;
                Eigen::Vector3d nA = Eigen::Vector3d::Zero(); // n_f A_f
                nA[axis] = side * area[axis];
                const bool in_grid = grid.contains(u);
                const std::int64_t b = in_grid ? grid.index(u) : -1;
                if (in_grid && samples.voxel_sample[static_cast<std::size_t>(b)] == static_cast<std::int32_t>(s))
                  continue; // inside the sample: the two sides cancel
                if (in_grid && material.inside[static_cast<std::size_t>(b)]) {
                  const auto [alpha_a, alpha_b] = face_coefficients(material, sf, a, b);
                  if (alpha_a != 0.0)
                    for (int t = 0; t < count_a; ++t)
                      if (const double w = sf.weights[sf.slot(a, t)]; w != 0.0)
                        faces.add(sf.frames[sf.slot(a, t)], (alpha_a * w) * nA);
                  if (alpha_b != 0.0)
                    for (int t = 0, count_b = sf.count(b); t < count_b; ++t)
                      if (const double w = sf.weights[sf.slot(b, t)]; w != 0.0)
                        faces.add(sf.frames[sf.slot(b, t)], (alpha_b * w) * nA);
                } else {
                  // The object's boundary: only this side's weights exist.
                  for (int t = 0; t < count_a; ++t) {
                    const std::size_t slot = sf.slot(a, t);
                    double w = sf.weights[slot];
                    if (boundary_extrapolation)
                      w += sf.gradients[slot][axis] * (0.5 * side * h[axis]);
                    if (w != 0.0)
                      faces.add(sf.frames[slot], w * nA);
                  }
                }
              }
          }
          const double inv_volume = 1.0 / sample.volume;
          for (shape_functions::Influence& f : sample.influences)
            f.gradient.setZero();
          for (std::size_t i = 0; i < faces.frames.size(); ++i) {
            const Eigen::Vector3d g = inv_volume * faces.sums[i];
            auto it = std::find_if(sample.influences.begin(), sample.influences.end(),
                                   [&](const shape_functions::Influence& f) { return f.frame == faces.frames[i]; });
            if (it != sample.influences.end()) {
              it->gradient = g;
            } else if (!g.isZero(0.0)) {
              shape_functions::Influence f;
              f.frame = faces.frames[i];
              f.weight = 0.0;
              f.gradient = g;
              sample.influences.push_back(f);
            }
          }
          std::stable_sort(sample.influences.begin(), sample.influences.end(),
                           [](const shape_functions::Influence& x, const shape_functions::Influence& y) {
                             return x.weight > y.weight;
                           });
        }
      });
}

void mark_rigid_samples(const shape_functions::ShapeFunctions& sf, Samples& samples) {
  for (Sample& s : samples.samples)
    s.rigid_frame = -2; // not yet seen
  for (std::size_t v = 0; v < samples.voxel_sample.size(); ++v) {
    const std::int32_t s = samples.voxel_sample[v];
    if (s < 0)
      continue;
    std::int32_t& owner = samples.samples[static_cast<std::size_t>(s)].rigid_frame;
    const std::int32_t o = sf.rigid_owner_of(static_cast<std::int64_t>(v));
    if (owner == -2)
      owner = o;
    else if (owner != o)
      owner = -1;
  }
  for (Sample& s : samples.samples)
    if (s.rigid_frame == -2)
      s.rigid_frame = -1;
}

} // namespace framesim::quadrature
