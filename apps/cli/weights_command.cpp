#include "weights_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/stopwatch.hpp"
#include "framesim/io/data_array.hpp"
#include "framesim/io/png_writer.hpp"
#include "framesim/io/slice_image.hpp"
#include "framesim/io/vti_writer.hpp"
#include "framesim/io/vtu_writer.hpp"
#include "framesim/material/material_nrrd.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "json_output.hpp"
#include "weights_statistics.hpp"

namespace framesim::cli {

namespace {

int parse_axis(const std::string& axis) {
  if (axis == "x")
    return 0;
  if (axis == "y")
    return 1;
  if (axis == "z")
    return 2;
  throw InputError(fmt::format("--slice-axis {}: must be x, y or z", axis));
}

std::vector<double> finite_or(const std::vector<double>& values, double replacement) {
  std::vector<double> out(values);
  for (double& v : out)
    if (!std::isfinite(v))
      v = replacement;
  return out;
}

} // namespace

void add_weights_command(CLI::App& app, WeightsArguments& arguments, int& exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "weights", "Material image, frame placement and shape functions of a scene, written for ParaView");
  cmd->add_option("scene", arguments.scene, "scene file (JSON, see docs/scene-format.md)")->required();
  cmd->add_option("-o,--output", arguments.output, "output directory (created if needed)")->required();
  cmd->add_option("--slice-axis", arguments.slice_axis, "axis perpendicular to the PNG slices")
      ->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--slice-index", arguments.slice_index, "voxel index of the PNG slices (-1: middle)");
  cmd->add_option("--frame", arguments.frame, "frame whose weight the PNG shows")->check(CLI::NonNegativeNumber);
  cmd->add_option("--max-frame-channels", arguments.max_frame_channels,
                  "write one weight channel per frame when there are at most this many frames")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", arguments.overrides,
                  "override a scene value before parsing, e.g. --set frames.count=200 --set output.compression=zlib");
  cmd->callback([&] {
    run_weights(arguments);
    exit_code = 0;
  });
}

void run_weights(const WeightsArguments& arguments) {
  const auto start = std::chrono::steady_clock::now();
  (void)parse_axis(arguments.slice_axis); // before the precomputation: a bad axis fails at once
  const scenefile::Scene scene = scenefile::load_scene(arguments.scene, arguments.overrides);
  const model::Precomputation pre = pipeline::precompute(scene);
  write_weights(scene, pre, arguments, start);
}

void write_weights(const scenefile::Scene& scene, const model::Precomputation& pre, const WeightsArguments& arguments,
                   std::chrono::steady_clock::time_point start) {
  const int axis = parse_axis(arguments.slice_axis);
  if (pre.placement.frames.empty())
    throw InputError(fmt::format("{}: the precomputation has no frames (precompute(frames=False)); nothing to write",
                                 scene.file.string()));
  const auto& material = pre.material;
  const auto& grid = material.grid;
  const auto& sf = pre.shape_functions;
  const auto& frames = pre.placement.frames;
  if (arguments.frame >= static_cast<int>(frames.size()))
    throw InputError(
        fmt::format("--frame {}: the scene has {} frames (0..{})", arguments.frame, frames.size(), frames.size() - 1));
  if (arguments.slice_index >= grid.dims[axis])
    throw InputError(fmt::format("--slice-index {}: the grid has {} voxels along {}", arguments.slice_index,
                                 grid.dims[axis], arguments.slice_axis));

  const WeightStatistics stats = weight_statistics(material, sf);
  if (!stats.all_finite)
    throw InternalError("non-finite weights or gradients: refusing to write results");

  std::error_code ec;
  std::filesystem::create_directories(arguments.output, ec);
  if (ec)
    throw InputError(fmt::format("cannot create output directory '{}': {}", arguments.output.string(), ec.message()));
  const auto out = [&](const std::string& name) { return arguments.output / name; };
  const auto write_start = std::chrono::steady_clock::now();
  std::vector<std::string> files;

  // Material image.
  {
    const std::vector<io::DataArray> arrays{
        io::DataArray::scalars<double>("youngs_modulus [Pa]", material.youngs_modulus),
        io::DataArray::scalars<double>("poisson_ratio", material.poisson_ratio),
        io::DataArray::scalars<double>("density [kg/m^3]", material.density),
        io::DataArray::scalars<std::uint8_t>("inside", material.inside),
        io::DataArray::scalars<std::int32_t>("material_label", material.label)};
    io::write_vti(grid, arrays, out("material.vti"), scene.simulation.output.compression);
    material::write_material_nrrd(material, out("material.nrrd"));
    files.insert(files.end(), {"material.vti", "material.nrrd"});
  }

  // Voronoi cells and top-k weights.
  const std::size_t n = static_cast<std::size_t>(grid.voxel_count());
  const std::vector<double> cell_distance = finite_or(pre.voronoi.distance, -1.0);
  {
    std::vector<std::int32_t> counts(n, 0);
    for (std::size_t v = 0; v < n; ++v)
      counts[v] = sf.count(static_cast<std::int64_t>(v));
    const auto k = static_cast<std::size_t>(sf.influences);
    std::vector<std::vector<std::int32_t>> slot_frames(k, std::vector<std::int32_t>(n));
    std::vector<std::vector<double>> slot_weights(k, std::vector<double>(n));
    for (std::size_t v = 0; v < n; ++v)
      for (std::size_t s = 0; s < k; ++s) {
        slot_frames[s][v] = sf.frames[v * k + s];
        slot_weights[s][v] = sf.weights[v * k + s];
      }
    std::vector<io::DataArray> arrays{io::DataArray::scalars<std::int32_t>("voronoi_cell", pre.voronoi.label),
                                      io::DataArray::scalars<double>("distance_to_frame [m]", cell_distance),
                                      io::DataArray::scalars<std::int32_t>("influence_count", counts)};
    for (std::size_t s = 0; s < k; ++s) {
      arrays.push_back(io::DataArray::scalars<std::int32_t>(fmt::format("frame_{}", s), slot_frames[s]));
      arrays.push_back(io::DataArray::scalars<double>(fmt::format("weight_{}", s), slot_weights[s]));
    }
    io::write_vti(grid, arrays, out("weights.vti"), scene.simulation.output.compression);
    files.push_back("weights.vti");
  }

  // One channel per frame (and the chosen frame's gradient), while that stays a reasonable file.
  std::vector<double> chosen_weight(n, 0.0);
  std::vector<Eigen::Vector3d> chosen_gradient(n, Eigen::Vector3d::Zero());
  for (std::size_t v = 0; v < n; ++v) {
    const int s = sf.find(static_cast<std::int64_t>(v), arguments.frame);
    if (s >= 0) {
      chosen_weight[v] = sf.weights[sf.slot(static_cast<std::int64_t>(v), s)];
      chosen_gradient[v] = sf.gradients[sf.slot(static_cast<std::int64_t>(v), s)];
    }
  }
  if (static_cast<int>(frames.size()) <= arguments.max_frame_channels) {
    std::vector<std::vector<double>> per_frame(frames.size(), std::vector<double>(n, 0.0));
    for (std::size_t v = 0; v < n; ++v)
      for (int s = 0; s < sf.influences; ++s) {
        const std::int32_t f = sf.frames[sf.slot(static_cast<std::int64_t>(v), s)];
        if (f >= 0)
          per_frame[static_cast<std::size_t>(f)][v] = sf.weights[sf.slot(static_cast<std::int64_t>(v), s)];
      }
    std::vector<io::DataArray> arrays;
    for (std::size_t f = 0; f < frames.size(); ++f)
      arrays.push_back(io::DataArray::scalars<double>(fmt::format("w_{}_{}", f, frames[f].name), per_frame[f]));
    arrays.push_back(io::DataArray::vectors(fmt::format("grad_w_{} [1/m]", arguments.frame), chosen_gradient));
    io::write_vti(grid, arrays, out("weights_per_frame.vti"), scene.simulation.output.compression);
    files.push_back("weights_per_frame.vti");
  }

  // Frames as points.
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::int32_t> index, seeds;
  std::vector<std::uint8_t> user;
  std::vector<double> cell_volume(frames.size(), 0.0);
  for (std::size_t v = 0; v < n; ++v)
    if (pre.voronoi.label[v] >= 0)
      cell_volume[static_cast<std::size_t>(pre.voronoi.label[v])] += grid.voxel_volume();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    positions.push_back(frames[f].rest_position);
    index.push_back(static_cast<std::int32_t>(f));
    seeds.push_back(static_cast<std::int32_t>(frames[f].seed_voxels.size()));
    user.push_back(frames[f].user ? 1 : 0);
  }
  {
    const std::vector<io::DataArray> arrays{io::DataArray::scalars<std::int32_t>("frame", index),
                                            io::DataArray::scalars<std::uint8_t>("user", user),
                                            io::DataArray::scalars<std::int32_t>("seed_voxels", seeds),
                                            io::DataArray::scalars<double>("cell_volume [m^3]", cell_volume)};
    io::write_vtu(positions, arrays, out("frames.vtu"));
    files.push_back("frames.vtu");
  }

  // Pictures.
  io::SliceOptions slice;
  slice.axis = axis;
  slice.index = arguments.slice_index;
  slice.markers = positions;
  {
    io::SliceOptions o = slice;
    o.colouring = io::SliceColouring::LOG;
    o.title = "E [Pa]";
    o.markers.clear();
    io::write_png(io::render_slice(grid, material.youngs_modulus, material.inside, o).image, out("slice_E.png"));
    files.push_back("slice_E.png");
  }
  {
    io::SliceOptions o = slice;
    o.colouring = io::SliceColouring::CATEGORICAL;
    o.title = "Voronoi cells";
    std::vector<double> labels(pre.voronoi.label.begin(), pre.voronoi.label.end());
    for (std::size_t f = 0; f < frames.size(); ++f)
      o.label_names.push_back(fmt::format("{} {}", f, frames[f].name));
    io::write_png(io::render_slice(grid, labels, material.inside, o).image, out("slice_voronoi.png"));
    files.push_back("slice_voronoi.png");
  }
  {
    io::SliceOptions o = slice;
    o.min = 0.0;
    o.max = 1.0;
    o.title =
        fmt::format("weight of frame {} {}", arguments.frame, frames[static_cast<std::size_t>(arguments.frame)].name);
    io::write_png(io::render_slice(grid, chosen_weight, material.inside, o).image,
                  out(fmt::format("slice_weight_frame{}.png", arguments.frame)));
    files.push_back(fmt::format("slice_weight_frame{}.png", arguments.frame));
  }
  {
    io::SliceOptions o = slice;
    o.title = fmt::format("distance to nearest frame ({}) [m]", distance::to_string(scene.shape_functions.metric));
    io::write_png(io::render_slice(grid, cell_distance, material.inside, o).image, out("slice_distance.png"));
    files.push_back("slice_distance.png");
  }
  const double write_seconds = seconds_since(write_start);

  // Machine-readable statistics.
  nlohmann::json j;
  j["scene"] = {{"name", scene.name}, {"file", std::filesystem::absolute(scene.file).string()}};
  j["grid"] = {{"dims", {grid.dims.x(), grid.dims.y(), grid.dims.z()}},
               {"voxel_size_m", {grid.spacing.x(), grid.spacing.y(), grid.spacing.z()}},
               {"origin_m", {grid.origin.x(), grid.origin.y(), grid.origin.z()}}};
  j["voxels"] = {{"total", grid.voxel_count()}, {"inside", material.inside_count()}};
  std::map<std::string, int> frames_per_material;
  for (const auto& f : frames) {
    const std::int32_t label = material.label[static_cast<std::size_t>(f.seed_voxels.front())];
    frames_per_material[label >= 0 && static_cast<std::size_t>(label) < material.label_names.size()
                            ? material.label_names[static_cast<std::size_t>(label)]
                            : std::to_string(label)] += 1;
  }
  j["frames"] = {{"total", frames.size()},
                 {"user", std::count_if(frames.begin(), frames.end(), [](const auto& f) { return f.user; })},
                 {"automatic", std::count_if(frames.begin(), frames.end(), [](const auto& f) { return !f.user; })},
                 {"per_material", frames_per_material},
                 {"placement_metric", distance::to_string(scene.placement.metric)},
                 {"lloyd_iterations", pre.placement.lloyd_iterations},
                 {"lloyd_converged", pre.placement.converged}};
  nlohmann::json frame_list = nlohmann::json::array();
  for (std::size_t f = 0; f < frames.size(); ++f)
    frame_list.push_back({{"name", frames[f].name},
                          {"user", frames[f].user},
                          {"position_m", {positions[f].x(), positions[f].y(), positions[f].z()}},
                          {"cell_volume_m3", cell_volume[f]}});
  j["frames"]["list"] = frame_list;
  j["shape_functions"] = to_json(stats);
  j["shape_functions"]["type"] = shape_functions::to_string(sf.kind);
  j["shape_functions"]["metric"] = distance::to_string(scene.shape_functions.metric);
  j["shape_functions"]["influences"] = sf.influences;
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& t : pre.timings)
    timings[t.stage] = t.seconds;
  timings["write outputs"] = write_seconds;
  timings["total"] = seconds_since(start);
  j["time_s"] = timings;
  files.push_back("stats.json");
  j["files"] = files;
  write_text(out("stats.json"), j.dump(2) + "\n");
  logger().info("wrote {} files to {}", files.size(), arguments.output.string());
}

} // namespace framesim::cli
