// The cantilever locking study (docs/design/004-locking-study.md): a homogeneous beam L = 2 m, 0.4 × 0.4 m,
// E = 1e6 Pa, ν = 0, clamped on an extra voxel layer x ∈ [−h, 0] (a user frame sourced on that region, all its
// DOFs fixed), a 1 N transverse (−z) tip load spread over the tip voxel layer, static, linear law. The tip
// deflection (mean z-displacement of the tip layer's voxel centres) is compared with Timoshenko beam theory for
// every frame count × sample mode × integration rule × a few other knobs, printed as a markdown table and written as
// JSON. A plain executable (no Google Benchmark): `cantilever_locking_bench [out.json] [--quick] [--fine] [--main]`
// (--main: only the main table, smoothed and fitted gradients, and its voxel-size check).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "framesim/core/log.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/region_force_energy.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/solve/newton.hpp"

namespace {

using namespace framesim;

constexpr double LENGTH = 2.0;
constexpr double WIDTH = 0.4;
constexpr double YOUNG = 1e6;
constexpr double LOAD = 1.0;

/// δ = PL³/(3EI) + PL/(κGA), κ = 10(1+ν)/(12+11ν), G = E/(2(1+ν)), ν = 0.
double timoshenko_deflection() {
  const double nu = 0.0;
  const double I = std::pow(WIDTH, 4) / 12.0;
  const double A = WIDTH * WIDTH;
  const double kappa = 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu);
  const double G = YOUNG / (2.0 * (1.0 + nu));
  return LOAD * std::pow(LENGTH, 3) / (3.0 * YOUNG * I) + LOAD * LENGTH / (kappa * G * A);
}

struct Config {
  double h = 0.05; ///< voxel size, metres
  int frames = 20; ///< total frames, the clamped root frame included
  quadrature::SampleMode mode = quadrature::SampleMode::VOXEL;
  int samples_per_frame = 0; ///< ELASTON target = samples_per_frame · frames
  bool moment_integration = false;
  distance::Metric metric = distance::Metric::COMPLIANCE;
  int influences = 4;
  int fit_order = 2;
  bool hessians = false;      ///< per-voxel ∇²w (voxel samples' Taylor shift)
  std::string label;          ///< study group
  bool reduced_shear = false; ///< with moment_integration: shear strains at the sample centre
  quadrature::GradientMode gradients = quadrature::GradientMode::SMOOTHED; ///< samples' ∇w (SampleOptions::gradients)
  kinematics::FrameType type = kinematics::FrameType::AFFINE;
};

Config with_gradients(Config c, quadrature::GradientMode g) {
  c.gradients = g;
  return c;
}

/// 0 centroid, 1 cubature, 2 cubature + reduced shear.
Config with_integration(Config c, int integration) {
  c.moment_integration = integration >= 1;
  c.reduced_shear = integration == 2;
  return c;
}

std::string integration_name(const Config& c) {
  return !c.moment_integration ? "centroid" : (c.reduced_shear ? "cubature+RS" : "cubature");
}

struct Result {
  Config config;
  double tip = 0.0;        ///< mean −z displacement of the tip layer, metres
  double centre_tip = 0.0; ///< −z displacement of the central tip voxels, metres
  std::size_t samples = 0;
  int regions = 0;
  std::size_t points = 0;
  double precompute_s = 0.0;
  double solve_s = 0.0;
  bool converged = false;
  int iterations = 0;
};

std::string mode_name(const Config& c) {
  switch (c.mode) {
  case quadrature::SampleMode::VOXEL:
    return "voxel";
  case quadrature::SampleMode::REGION:
    return "region";
  case quadrature::SampleMode::ELASTON:
    return "elaston×" + std::to_string(c.samples_per_frame);
  }
  return "?";
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Result run_config(const Config& c) {
  const auto t0 = std::chrono::steady_clock::now();
  const int nx = static_cast<int>(std::lround(LENGTH / c.h)) + 1;
  const int ny = static_cast<int>(std::lround(WIDTH / c.h));
  geometry::VoxelGrid grid;
  grid.dims = {nx, ny, ny};
  grid.spacing = Eigen::Vector3d::Constant(c.h);
  grid.origin = Eigen::Vector3d(-c.h, -0.5 * WIDTH, -0.5 * WIDTH);
  material::MaterialImage m = material::MaterialImage::empty(grid);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    m.inside[u] = 1;
    m.youngs_modulus[u] = YOUNG;
    m.poisson_ratio[u] = 0.0;
    m.density[u] = 1000.0;
    m.label[u] = 0;
  }
  placement::FrameSource root;
  root.kind = placement::FrameSource::Kind::REGION;
  root.box = Eigen::AlignedBox3d(Eigen::Vector3d(-c.h, -1.0, -1.0), Eigen::Vector3d(0.0, 1.0, 1.0));
  root.name = "root";
  placement::PlacementOptions placement;
  placement.count = c.frames - 1;
  placement.metric = c.metric;
  const placement::FramePlacement frames = placement::place_frames(m, std::span(&root, 1), placement);
  shape_functions::ShapeFunctionOptions sfo;
  sfo.influences = c.influences;
  sfo.metric = c.metric;
  sfo.hessians = c.hessians;
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames.frames, sfo);
  quadrature::SampleOptions so;
  so.mode = c.mode;
  so.fit_order = c.fit_order;
  so.target_count = c.samples_per_frame * c.frames;
  so.gradients = c.gradients;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, so);
  const auto type = c.type;
  energy::ElasticEnergyOptions eo;
  eo.law = constitutive::LawKind::LINEAR;
  eo.moment_integration = c.moment_integration;
  eo.reduced_shear = c.reduced_shear;
  auto elastic = std::make_shared<energy::ElasticEnergy>(type, sf.frame_positions, samples.samples, eo);
  const energy::MassPoints points = energy::mass_points(m, sf);
  const kinematics::LinearMap map(type, sf.frame_positions, points.points, kinematics::MapOrder::POINT);
  const Eigen::AlignedBox3d tip_box(Eigen::Vector3d(LENGTH - c.h, -1.0, -1.0), Eigen::Vector3d(LENGTH + 1.0, 1.0, 1.0));
  auto load = std::make_shared<energy::LinearEnergy>(
      energy::region_force_energy(map, points.volumes, tip_box, Eigen::Vector3d(0.0, 0.0, -LOAD)));
  energy::TotalEnergy total(elastic->dof_count());
  total.add(elastic);
  total.add(load);
  const Eigen::VectorXd rest = kinematics::rest_dofs(type, sf.frame_positions);
  const std::vector<std::int32_t> clamped = {0};
  const energy::ReducedObjective reduced(total, energy::fixed_frame_mask(type, sf.frame_count(), clamped), rest);
  Result r;
  r.config = c;
  r.samples = samples.size();
  r.regions = samples.region_count;
  r.points = elastic->map().point_count();
  r.precompute_s = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  Eigen::VectorXd q = reduced.to_reduced(rest);
  solve::NewtonOptions newton;
  newton.gradient_tolerance = 1e-10;
  const solve::SolveReport report = solve::newton(reduced, q, newton);
  r.solve_s = seconds_since(t1);
  r.converged = report.converged();
  r.iterations = report.iterations;

  const std::vector<Eigen::Vector3d> x = map.points(reduced.to_full(q));
  double sum = 0.0, centre = 0.0;
  int n = 0, nc = 0;
  for (std::size_t p = 0; p < x.size(); ++p) {
    const Eigen::Vector3d& p0 = points.points[p].rest_position;
    if (p0.x() < LENGTH - c.h)
      continue;
    const double dz = x[p].z() - p0.z();
    sum += dz;
    ++n;
    if (std::abs(p0.y()) < c.h && std::abs(p0.z()) < c.h) {
      centre += dz;
      ++nc;
    }
  }
  r.tip = -sum / n;
  r.centre_tip = -centre / nc;
  return r;
}

std::string pct(double tip, double reference) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f%%", 100.0 * (tip / reference - 1.0));
  return buf;
}

void print_row(const Result& r, double reference) {
  const Config& c = r.config;
  std::printf(
      "| %s | %s | %.3f | %d | %s | %s | %s | k=%d | p=%d%s | %zu (%d) | %zu | %.4e | %s | %.4e | %.2f | %.2f |%s\n",
      c.label.c_str(), std::string(to_string(c.gradients)).c_str(), c.h, c.frames, mode_name(c).c_str(),
      integration_name(c).c_str(), c.metric == distance::Metric::COMPLIANCE ? "compliance" : "euclidean", c.influences,
      c.fit_order, c.hessians ? ",∇²w" : "", r.samples, r.regions, r.points, r.tip, pct(r.tip, reference).c_str(),
      r.centre_tip, r.precompute_s, r.solve_s, r.converged ? "" : " NOT CONVERGED");
  std::fflush(stdout);
}

std::string to_json(const Result& r, double reference) {
  const Config& c = r.config;
  std::ostringstream o;
  o.precision(8);
  o << "{\"group\": \"" << c.label << "\", \"gradients\": \"" << to_string(c.gradients) << "\", \"h\": " << c.h
    << ", \"frames\": " << c.frames << ", \"mode\": \"" << mode_name(c)
    << "\", \"samples_per_frame\": " << c.samples_per_frame << ", \"integration\": \"" << integration_name(c)
    << "\", \"metric\": \"" << (c.metric == distance::Metric::COMPLIANCE ? "compliance" : "euclidean")
    << "\", \"influences\": " << c.influences << ", \"fit_order\": " << c.fit_order
    << ", \"voxel_hessians\": " << (c.hessians ? "true" : "false") << ", \"samples\": " << r.samples
    << ", \"regions\": " << r.regions << ", \"points\": " << r.points << ", \"tip_deflection\": " << r.tip
    << ", \"relative_error\": " << (r.tip / reference - 1.0) << ", \"centre_tip_deflection\": " << r.centre_tip
    << ", \"precompute_s\": " << r.precompute_s << ", \"solve_s\": " << r.solve_s
    << ", \"converged\": " << (r.converged ? "true" : "false") << ", \"newton_iterations\": " << r.iterations << "}";
  return o.str();
}

} // namespace

int main(int argc, char** argv) {
  std::string out_path;
  bool quick = false, fine = false, main_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick")
      quick = true;
    else if (a == "--fine")
      fine = true;
    else if (a == "--main")
      main_only = true;
    else
      out_path = a;
  }
  logger().set_level(spdlog::level::warn);
  const double reference = timoshenko_deflection();
  std::printf("Timoshenko tip deflection %.5e m (L = %g m, %g × %g m, E = %g Pa, ν = 0, P = %g N)\n\n", reference,
              LENGTH, WIDTH, WIDTH, YOUNG, LOAD);
  std::printf("| group | gradients | h | frames | samples | integration | metric | k | fit | #samples (regions) | "
              "#points | tip (m) | "
              "error | centre tip (m) | precompute (s) | solve (s) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");

  std::vector<Config> configs;
  const std::vector<int> frame_counts = quick ? std::vector<int>{10, 20} : std::vector<int>{5, 10, 20, 40};
  // The main table: gradients × frames × sample mode × integration.
  for (auto g : {quadrature::GradientMode::SMOOTHED, quadrature::GradientMode::FITTED})
    for (int n : frame_counts)
      for (int integration : {0, 1, 2}) {
        for (auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION})
          configs.push_back(with_gradients(
              with_integration({0.05, n, mode, 0, false, distance::Metric::COMPLIANCE, 4, 2, false, "main"},
                               integration),
              g));
        for (int spf : {16, 32, 64})
          configs.push_back(with_gradients(with_integration({0.05, n, quadrature::SampleMode::ELASTON, spf, false,
                                                             distance::Metric::COMPLIANCE, 4, 2, false, "main"},
                                                            integration),
                                           g));
      }
  if (main_only) {
    // The voxel-size check of the main table (smoothed gradients): voxel and region samples, centroid and cubature.
    for (double h : {0.04, 0.025})
      for (int n : frame_counts)
        for (int integration : {0, 1}) {
          for (auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION})
            configs.push_back(with_integration(
                {h, n, mode, 0, false, distance::Metric::COMPLIANCE, 4, 2, false, "voxel size"}, integration));
          configs.push_back(with_integration({h, n, quadrature::SampleMode::ELASTON, 32, false,
                                              distance::Metric::COMPLIANCE, 4, 2, false, "voxel size"},
                                             integration));
        }
  }
  if (main_only)
    // Quadratic frames (30 DOFs each) against locking, smoothed gradients.
    for (int n : frame_counts)
      for (int integration : {0, 1})
        for (auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION}) {
          Config c = with_integration(
              {0.05, n, mode, 0, false, distance::Metric::COMPLIANCE, 4, 2, false, "quadratic frames"}, integration);
          c.type = kinematics::FrameType::QUADRATIC;
          configs.push_back(c);
        }
  if (!quick && !main_only) {
    // Knobs at 10, 20 and 40 frames, for the voxel reference and the region samples with each integration.
    const auto knob = [&](const char* group, int k, int fit, distance::Metric metric, bool hessians) {
      for (int n : {10, 20, 40}) {
        configs.push_back({0.05, n, quadrature::SampleMode::VOXEL, 0, false, metric, k, fit, hessians, group});
        for (int integration : {0, 1, 2})
          configs.push_back(with_integration(
              {0.05, n, quadrature::SampleMode::REGION, 0, false, metric, k, fit, hessians, group}, integration));
      }
    };
    for (int k : {3, 6, 8, 12, 16})
      knob("influences", k, 2, distance::Metric::COMPLIANCE, false);
    for (int n : {10, 20, 40})
      for (int spf : {16, 32, 64})
        for (int integration : {0, 1, 2})
          configs.push_back(with_integration({0.05, n, quadrature::SampleMode::ELASTON, spf, false,
                                              distance::Metric::COMPLIANCE, 8, 2, false, "elaston k=8"},
                                             integration));
    knob("fit order 1", 4, 1, distance::Metric::COMPLIANCE, false);
    knob("euclidean", 4, 2, distance::Metric::EUCLIDEAN, false);
    for (int n : {10, 20, 40})
      configs.push_back(with_integration(
          {0.05, n, quadrature::SampleMode::VOXEL, 0, false, distance::Metric::COMPLIANCE, 4, 2, true, "voxel ∇²w"},
          1));
  }
  if (fine)
    for (int n : {5, 10, 20, 40}) {
      configs.push_back(
          {0.025, n, quadrature::SampleMode::VOXEL, 0, false, distance::Metric::COMPLIANCE, 4, 2, false, "h = 0.025"});
      for (int integration : {0, 1, 2})
        configs.push_back(with_integration({0.025, n, quadrature::SampleMode::REGION, 0, false,
                                            distance::Metric::COMPLIANCE, 4, 2, false, "h = 0.025"},
                                           integration));
      for (int spf : {16, 32, 64})
        configs.push_back(with_integration({0.025, n, quadrature::SampleMode::ELASTON, spf, false,
                                            distance::Metric::COMPLIANCE, 4, 2, false, "h = 0.025"},
                                           1));
    }

  if (!quick && !main_only)
    // Robustness of the recommended configuration (region samples + cubature) against the voxel reference, over
    // frame counts and voxel sizes.
    for (double h : {0.05, 0.04, 0.025})
      for (int n : {8, 12, 15, 17, 20, 22, 25, 30, 35}) {
        configs.push_back(
            {h, n, quadrature::SampleMode::VOXEL, 0, false, distance::Metric::COMPLIANCE, 4, 2, false, "robustness"});
        for (int fit : {2, 1})
          configs.push_back(with_integration({h, n, quadrature::SampleMode::REGION, 0, false,
                                              distance::Metric::COMPLIANCE, 4, fit, false, "robustness"},
                                             1));
      }

  std::vector<std::string> json;
  for (const Config& c : configs) {
    const Result r = run_config(c);
    print_row(r, reference);
    json.push_back(to_json(r, reference));
  }
  if (!out_path.empty()) {
    std::ofstream f(out_path);
    f << "{\"timoshenko_tip_deflection\": " << reference << ",\n \"results\": [\n";
    for (std::size_t i = 0; i < json.size(); ++i)
      f << "  " << json[i] << (i + 1 < json.size() ? ",\n" : "\n");
    f << "]}\n";
  }
  return 0;
}
